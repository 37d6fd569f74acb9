#include "apps/solve_core.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>

#include "apps/model_builder.h"
#include "apps/problem_family.h"
#include "dae/forward_integrator.h"
#include "ocp/problem/control_parameterization.h"
#include "ocp/solution.h"
#include "ocp/solve.h"
#include "ocp/solve_parametric.h"
#include "ocp/solver_summary.h"

namespace apps {

SolveOutcome SolveLoaded(const LoadedProblem& p, bool log, ocp::ThreadBudget* threads,
                         const Eigen::VectorXd& initial, const SolveHooks& hooks) {
  const auto start = std::chrono::steady_clock::now();
  SolveOutcome out;
  ocp::SolverOptions options = p.spec.solver.options;
  options.thread_budget = threads;
  options.cancel = hooks.cancel;
  if (log && options.transcription == ocp::Transcription::kCollocation) {
    options.log_to_stdout = true;  // IPOPT's own columns (inf_pr, inf_du, mu, alpha)
  }
  const bool print_lines = log && options.transcription != ocp::Transcription::kCollocation;
  if (print_lines || hooks.on_iteration) {
    options.iteration_callback = [print_lines, &hooks](const ocp::IterationRecord& r) {
      if (print_lines) ocp::PrintIterationLine(r);
      if (hooks.on_iteration) hooks.on_iteration(r);
    };
  }
  // An initial state the constraints cannot absorb within initial_state.max_correction is the
  // file's fault (exit 2, like simulate), not an optimiser failure: check it before iterating.
  const Eigen::VectorXd start_c = initial.size() ? initial : p.problem.InitialCoefficients();
  WithFile(p.spec.file, [&]() {
    const ocp::ControlParameterization parameterization = p.problem.MakeParameterization();
    const ocp::ParameterizedControl guess(parameterization, start_c);
    dae::ForwardIntegrator(*p.model, options.integrator)
        .MakeConsistent(p.spec.t0, p.problem.InitialPositions(), p.problem.InitialVelocities(),
                        guess, p.problem.held_q, p.problem.held_v,
                        p.problem.max_initial_correction);
  });
  ocp::SolverSummary summary;
  ocp::Solution solution;
  RunInfo& info = out.info;
  if (FileProblemFamily::Needed(p.spec)) {
    // Co-design and free final time: the family of problems over [c, tf, variables].
    const FileProblemFamily family(p.tree, p.spec.file, p.spec);
    ocp::ParametricSolution result;
    WithFile(p.spec.file, [&]() {
      ocp::SolveParametric(options, family, family.Space(), p.spec.tf, start_c,
                           [](const ocp::Problem& q) { return OutputTimes(q); }, &summary,
                           &result);
    });
    solution = result.solution;
    if (p.spec.free_final_time) info.tf = result.tf;
    if (result.free_time.computed) {
      info.hamiltonian_tf = result.free_time.hamiltonian_tf;
      info.free_time_residual = result.free_time.residual;
      info.free_time_relative = result.free_time.relative;
      info.hamiltonian_relative_spread = result.free_time.relative_spread;
    }
    info.solved_problem = std::make_shared<const ocp::Problem>(result.problem);
    for (size_t k = 0; k < p.spec.variables.size(); ++k)
      info.variables.emplace_back(p.spec.variables[k].name, result.variables[k]);
  } else {
    WithFile(p.spec.file, [&]() {
      ocp::Solve(options, p.problem, OutputTimes(p), start_c, &summary, &solution);
    });
  }

  info.command = "solve";
  info.converged = summary.termination_type == ocp::TerminationType::kConverged;
  info.stop_reason = ocp::TerminationTypeName(summary.termination_type);
  info.message = summary.message;
  info.iterations = summary.num_iterations;
  // The optimiser's solves and the final forward and backward solve of ocp::Solve.
  info.forward_solves = summary.forward_solves + 1;
  info.backward_solves = summary.backward_solves + 1;
  info.gradient_norm = summary.final_gradient_norm;
  info.relative_gradient_norm = summary.final_relative_gradient_norm;
  info.coefficients = solution.coefficients;
  info.constraints = summary.constraints;
  info.collocation = summary.collocation;
  info.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  info.threads = threads ? threads->capacity() : 1;
  out.history = summary.iterations;
  if (summary.termination_type == ocp::TerminationType::kInterrupted) {
    out.interrupted = true;
    out.error = "interrupted: " + summary.message;
    return out;
  }
  // A time limit that expired inside the first evaluation leaves no accepted point, but the
  // final solve of ocp::Solve (run after the limit is lifted) has simulated the initial guess:
  // those are the outputs, marked not converged (TIME_LIMIT). Any other failure there leaves
  // nothing to write.
  const bool time_limit_at_start =
      summary.termination_type == ocp::TerminationType::kTimeLimit && !summary.IsSolutionUsable();
  if (!summary.IsSolutionUsable() && !time_limit_at_start) {
    out.error = "the optimiser failed (" + info.stop_reason + "): " + summary.message;
    return out;
  }
  if (time_limit_at_start) {
    info.message += "; the outputs are those of the initial guess, simulated after the limit";
  }
  if (!solution.ok) {
    out.error = "the final solve of the optimal control failed: " + solution.message;
    return out;
  }
  SimulationResult& sim = out.simulation;
  sim.ok = true;
  sim.trajectory = solution.trajectory;
  sim.cost = solution.cost;
  sim.running_cost = solution.running_cost;
  sim.terminal_cost = solution.terminal_cost;
  sim.max_constraint_violation = solution.trajectory.MaxConstraintViolation();
  sim.wall_seconds = info.wall_seconds;
  // A solve that stopped without converging but left a usable point has complete outputs; the
  // caller reports the non-convergence.
  out.ok = true;
  return out;
}

}  // namespace apps
