// Solving an optimal control problem with hard constraints (docs/constrained-control.md §3):
//
//     Problem -> ConstrainedControlProblem (J, the constraint functionals and their adjoint
//                gradients) -> optim::Minimize (IPOPT or the gradient projection) -> final
//                forward and backward solve on the output grid -> Solution.
//
// No continuation stages (the constrained minimisers keep their own state). The summary's
// termination: kConverged when the minimiser converged with every constraint within
// constraint_tolerance; kInfeasible when it stopped with a larger violation (IPOPT's
// restoration phase ends at a point of least violation; the gradient projection at its last
// iterate) — the solution is then that point, simulated; kEvaluationFailure when the start
// cannot be evaluated; else kNoConvergence. The constraints are reported with their
// multipliers (SolverSummary::constraints).
#pragma once

#include <vector>

#include <Eigen/Core>

#include "ocp/problem/problem.h"
#include "ocp/solution.h"
#include "ocp/solver_options.h"
#include "ocp/solver_summary.h"

namespace ocp {

// options.method must be kIpopt or kGradientProjection (common::InputError otherwise, and for
// kIpopt in a build without IPOPT).
void SolveConstrained(const SolverOptions& options, const Problem& problem,
                      const std::vector<double>& output_times,
                      const Eigen::VectorXd& initial_coefficients, SolverSummary* summary,
                      Solution* solution);

}  // namespace ocp
