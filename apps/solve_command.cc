// dmoc solve FILE: the optimal control, with the iteration log as it runs and a summary.
#include <algorithm>
#include <thread>

#include <fmt/format.h>

#include "apps/commands.h"
#include "apps/outputs.h"
#include "apps/solve_core.h"

namespace apps {

int RunSolve(const RunOptions& options) {
  const LoadedProblem p = LoadProblem(options.file, options.overrides);
  const FigureOptions figures =
      MakeFigureOptions(options.plot, options.plot_format, options.plot_columns, *p.model);
  const std::string dir = OutputDirectory(options.out, p);
  PrepareOutputDirectory(dir);  // an unusable --out is found before the solve, not after
  if (!options.quiet) {
    const auto count = [](long n, const char* what) {
      return fmt::format("{} {}{}", n, what, n == 1 ? "" : "s");
    };
    fmt::print("{}: {} ({}, {}, {}, {})\n", p.spec.name, p.spec.description,
               count(p.model->nq(), "coordinate"), count(p.model->nlambda(), "multiplier"),
               count(p.model->nu(), "input"),
               count(p.problem.InitialCoefficients().size(), "control coefficient"));
  }
  // The solve's own thread and, for the Gauss-Newton model's rows, the others.
  const unsigned cores = std::thread::hardware_concurrency();
  ocp::ThreadBudget threads(options.threads > 0 ? options.threads : std::max(1u, cores));
  const ocp::ThreadBudget::Lease own(&threads);
  const Eigen::VectorXd initial =
      options.init.empty() ? Eigen::VectorXd() : CoefficientsFromSummary(p, options.init);
  const SolveOutcome out = SolveLoaded(p, !options.quiet, &threads, initial);
  if (!out.ok) {
    fmt::print(stderr, "error: {}: {}\n", p.spec.file, out.error);
    return kExitNumericalFailure;
  }
  const std::vector<std::string> files =
      WriteRunOutputs(dir, p, out.simulation, out.info, figures);
  const RunInfo& i = out.info;
  fmt::print("{}: {} after {} iterations ({} forward, {} backward solves, {:.2f} s)\n",
             p.spec.name, i.stop_reason, i.iterations, i.forward_solves, i.backward_solves,
             i.wall_seconds);
  fmt::print("  J = {:.10g} (running {:.6g}, terminal {:.6g}), |gradient| = {:.3g}, max "
             "constraint violation {:.2g}\n",
             out.simulation.cost, out.simulation.running_cost, out.simulation.terminal_cost,
             i.gradient_norm, out.simulation.max_constraint_violation);
  for (const ocp::ConstraintReport& c : i.constraints)
    fmt::print("  constraint {} = {:.10g} (in [{:.6g}, {:.6g}]), multiplier {:.6g}{}\n", c.name,
               c.value, c.lower, c.upper, c.multiplier, c.active ? ", active" : "");
  if (i.collocation.used) {
    fmt::print("  collocation: J (NLP) = {:.10g}, J (re-simulated with IDAS, above) = {:.10g}, "
               "relative difference {:.2e}; {} mesh intervals, {} variables\n",
               i.collocation.nlp_cost, out.simulation.cost,
               (i.collocation.nlp_cost - out.simulation.cost) /
                   std::max(1.0, std::abs(out.simulation.cost)),
               i.collocation.mesh_intervals, i.collocation.variables);
  }
  if (!i.message.empty()) fmt::print("  {}\n", i.message);
  for (const std::string& f : files) fmt::print("  wrote {}\n", f);
  if (!i.converged) {
    fmt::print(stderr, "error: {}: the optimiser did not converge ({}): {}\n", p.spec.file,
               i.stop_reason, i.message);
    return kExitNumericalFailure;
  }
  return kExitOk;
}

}  // namespace apps
