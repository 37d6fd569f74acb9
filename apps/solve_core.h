// One optimal control solve of a loaded problem, shared by `dmoc solve` and the batch jobs:
// ocp::Solve with the file's solver options (OcpObjective -> Minimize -> a final forward and
// backward solve), sampled on the control grid nodes for the outputs.
#pragma once

#include <string>

#include <Eigen/Core>

#include "apps/loaded_problem.h"
#include "apps/run_outputs.h"
#include "ocp/thread_budget.h"

namespace apps {

struct SolveOutcome {
  bool ok = false;        // a usable solution (converged or not) was found and simulated
  std::string error;      // when !ok: why (integration or optimiser failure)
  SimulationResult simulation;
  RunInfo info;
};

// With log, prints the iteration table to stdout as the solve runs. threads: what the solve may
// borrow beside its own (ocp::SolverOptions::thread_budget; null: nothing). Throws
// common::InputError for invalid input only; numerical trouble is reported in the outcome.
// initial: the control coefficients to start from (empty: the file's initial guess).
SolveOutcome SolveLoaded(const LoadedProblem& p, bool log, ocp::ThreadBudget* threads = nullptr,
                         const Eigen::VectorXd& initial = Eigen::VectorXd());

}  // namespace apps
