// The one entry point for an optimal control problem (DESIGN.md 2.4):
//
//     Problem -> OcpObjective (forward + adjoint, integration tolerances from
//                options.integrator) -> ocp::Minimize (options.method) -> final forward and
//                backward solve on an output grid -> Solution.
//
// Invalid problems or options throw dae::InputError; everything that happens during the solve
// is reported in *summary (termination type, message) and solution->ok / message.
#pragma once

#include <vector>

#include "ocp/problem.h"
#include "ocp/solution.h"
#include "ocp/solver_options.h"
#include "ocp/solver_summary.h"

namespace ocp {

// The default output grid: 4 points per control interval (so every node is on it), at least
// 201 points, uniform on [t0, tf].
std::vector<double> DefaultOutputTimes(const Problem& problem);

void Solve(const SolverOptions& options, const Problem& problem, SolverSummary* summary,
           Solution* solution);
// With an explicit output grid (increasing, in [t0, tf]) and initial coefficients (empty: the
// problem's initial guess).
void Solve(const SolverOptions& options, const Problem& problem,
           const std::vector<double>& output_times, const Eigen::VectorXd& initial_coefficients,
           SolverSummary* summary, Solution* solution);

}  // namespace ocp
