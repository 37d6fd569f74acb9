// One optimal control solve of a loaded problem, shared by `dmoc solve` and the batch jobs:
// ocp::Solve with the file's solver options (OcpObjective -> Minimize -> a final forward and
// backward solve), sampled on the control grid nodes for the outputs.
#pragma once

#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "apps/loaded_problem.h"
#include "apps/run_outputs.h"
#include "ocp/minimizers/iteration_record.h"
#include "ocp/thread_budget.h"

namespace apps {

struct SolveOutcome {
  bool ok = false;        // a usable solution (converged or not) was found and simulated
  bool interrupted = false;  // hooks.cancel stopped the solve (then !ok)
  std::string error;      // when !ok: why (integration or optimiser failure, interruption)
  SimulationResult simulation;
  RunInfo info;
  std::vector<ocp::IterationRecord> history;  // the optimiser's log, iteration 0 first
};

// What a caller other than the command line (the Python module) adds to a solve.
struct SolveHooks {
  // ocp::MinimizerOptions::cancel: once true, the solve stops before its next evaluation.
  const std::atomic<bool>* cancel = nullptr;
  // Called after every iteration (iteration 0 included), after the log line, on the solve's
  // thread.
  std::function<void(const ocp::IterationRecord&)> on_iteration;
};

// With log, prints the iteration table to stdout as the solve runs. threads: what the solve may
// borrow beside its own (ocp::SolverOptions::thread_budget; null: nothing). Throws
// common::InputError for invalid input only; numerical trouble is reported in the outcome.
// initial: the control coefficients to start from (empty: the file's initial guess).
SolveOutcome SolveLoaded(const LoadedProblem& p, bool log, ocp::ThreadBudget* threads = nullptr,
                         const Eigen::VectorXd& initial = Eigen::VectorXd(),
                         const SolveHooks& hooks = SolveHooks());

}  // namespace apps
