// dmoc reference FILE: the minimal-coordinate reference solution (problems/reference/) of a
// problem whose file names a reference model, written like a solve's outputs so that
// `dmoc compare` can put the two side by side.
#include <fmt/format.h>

#include "apps/commands.h"
#include "apps/design_file.h"
#include "apps/model_builder.h"
#include "apps/outputs.h"
#include "apps/reference_builder.h"
#include "apps/run_outputs.h"
#include "common/input_error.h"

#include "problems/reference/solve_reference.h"

namespace apps {

int RunReference(const RunOptions& options) {
  if (IsDesignFile(options.file)) return RunDesignReference(options);
  const LoadedProblem p = LoadProblem(options.file, options.overrides);
  const FigureOptions figures =
      MakeFigureOptions(options.plot, options.plot_format, options.plot_columns, *p.model);
  const problems::ReferenceProblem rp = BuildReferenceProblem(p);
  const std::string dir = OutputDirectory(options.out, p, "-reference");
  PrepareOutputDirectory(dir);  // before the reference solve (minutes on the chains)
  problems::ReferenceOptions ro;
  ro.output_times = OutputTimes(p);
  ro.verbose = !options.quiet;
  if (p.spec.reference_shooting_intervals > 0)
    ro.shooting.intervals = p.spec.reference_shooting_intervals;
  ro.continuation = p.spec.reference_continuation;
  const problems::ReferenceSolution ref = WithFile(p.spec.file, [&]() {
    return problems::SolveReference(rp, ro);
  });
  if (ref.status != problems::ReferenceStatus::kConverged) {
    fmt::print(stderr, "error: {}: the reference solve did not converge: {}\n", p.spec.file,
               ref.message);
    return kExitNumericalFailure;
  }
  SimulationResult sim;
  sim.ok = true;
  sim.trajectory.t = ref.t;
  sim.trajectory.u = ref.u;
  sim.trajectory.q = ref.q;
  sim.trajectory.v = ref.v;
  sim.trajectory.lambda = ref.lambda;
  sim.cost = ref.J;
  sim.running_cost = ref.J_running;
  sim.terminal_cost = ref.J_terminal;
  // How well the reference's descriptor quantities satisfy the descriptor constraints.
  dae::ModelData data = p.model->CreateData();
  sim.trajectory.phi_norm = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(ref.t.size()));
  for (size_t k = 0; k < ref.t.size(); ++k) {
    p.model->Calc(ref.q.col(k), ref.v.col(k), ref.u.col(k), &data);
    if (data.phi.size()) sim.trajectory.phi_norm[k] = data.phi.cwiseAbs().maxCoeff();
  }
  sim.max_constraint_violation = sim.trajectory.MaxConstraintViolation();
  sim.wall_seconds = ref.wall_seconds;
  RunInfo info;
  info.command = "reference";
  info.converged = true;
  info.stop_reason = "CONVERGENCE";
  info.message = ref.BriefReport();
  info.iterations = ref.newton_iterations;
  info.wall_seconds = ref.wall_seconds;
  const std::vector<std::string> files = WriteRunOutputs(dir, p, sim, info, figures);
  fmt::print("{}: reference J = {:.12g} (running {:.8g}, terminal {:.8g}), {} Newton "
             "iterations, {:.2f} s\n  {}\n",
             p.spec.name, ref.J, ref.J_running, ref.J_terminal, ref.newton_iterations,
             ref.wall_seconds, ref.BriefReport());
  for (const std::string& f : files) fmt::print("  wrote {}\n", f);
  return kExitOk;
}

}  // namespace apps
