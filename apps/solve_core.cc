#include "apps/solve_core.h"

#include <chrono>
#include <cstdio>

#include <fmt/format.h>

// The optimal control objective arrives in ocp/ after the optimisers; until it is there the
// command line builds without `solve` (and says so) instead of not building.
#if __has_include("ocp/ocp_objective.h")
#define DMOC_HAVE_OCP_OBJECTIVE 1
#include "ocp/minimize.h"
#include "ocp/ocp_objective.h"
#include "ocp/solver_summary.h"
#endif

#include "apps/model_builder.h"
#include "dae/input_error.h"

namespace apps {

#ifdef DMOC_HAVE_OCP_OBJECTIVE

bool SolverAvailable() { return true; }

SolveOutcome SolveLoaded(const LoadedProblem& p, bool log) {
  const auto start = std::chrono::steady_clock::now();
  SolveOutcome out;
  ocp::SolverOptions options = p.spec.solver.options;
  if (log) {
    std::fputs((ocp::FormatIterationHeader() + "\n").c_str(), stdout);
    options.iteration_callback = [](const ocp::IterationRecord& r) {
      std::fputs((ocp::FormatIterationLine(r) + "\n").c_str(), stdout);
      std::fflush(stdout);
    };
  }
  ocp::OcpObjective objective =
      WithFile(p.spec.file, [&]() { return ocp::OcpObjective(p.problem, options.integrator); });
  Eigen::VectorXd c = p.problem.InitialCoefficients();
  ocp::SolverSummary summary;
  WithFile(p.spec.file, [&]() { ocp::Minimize(options, &objective, &c, &summary); });

  RunInfo& info = out.info;
  info.command = "solve";
  info.converged = summary.termination_type == ocp::TerminationType::kConverged;
  info.stop_reason = ocp::TerminationTypeName(summary.termination_type);
  info.message = summary.message;
  info.iterations = summary.num_iterations;
  info.forward_solves = summary.forward_solves;
  info.backward_solves = summary.backward_solves;
  info.gradient_norm = summary.final_gradient_norm;
  if (!summary.IsSolutionUsable()) {
    out.error = "the optimiser failed (" + info.stop_reason + "): " + summary.message;
    return out;
  }
  // The outputs come from one more forward solve of the optimal control on the output grid.
  const ocp::ControlParameterization parameterization = p.problem.MakeParameterization();
  const ocp::ParameterizedControl control(parameterization, c);
  out.simulation = Simulate(p, control);
  info.forward_solves += 1;
  if (!out.simulation.ok) {
    out.error = "integration of the optimal control failed: " + out.simulation.message;
    return out;
  }
  // A line-search or evaluation failure that still left a usable point is the optimiser's
  // failure to converge, not a crash: report it but keep the outputs.
  out.ok = true;
  info.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

#else

bool SolverAvailable() { return false; }

SolveOutcome SolveLoaded(const LoadedProblem& p, bool) {
  throw dae::InputError(p.spec.file, "this build has no optimal control solver "
                                     "(ocp/ocp_objective.h was missing when it was compiled)");
}

#endif

}  // namespace apps
