// The solve of a problem with terminal constraints and a free final time and/or design
// variables (docs/free-time-and-codesign.md §5, docs/constrained-control.md §7):
//
//     ProblemFamily -> ConstrainedParametricProblem over z = [c, tf, p] -> optim::Minimize
//     (IPOPT or the gradient projection) -> the verdict of constrained_verdict.h -> the final
//     forward and backward solve of the problem at the optimum on its output grid, and, for a
//     free tf, the free-final-time condition from the Lagrangian's adjoint (hamiltonian.h).
//
// The variables' scales are the metric of ParametricObjective (the control's Gram diagonal,
// the final time's and the variables' scales), for IPOPT through its user scaling.
#pragma once

#include <functional>
#include <vector>

#include <Eigen/Core>

#include "ocp/objective/parametric_objective.h"
#include "ocp/solve_parametric.h"
#include "ocp/solver_options.h"
#include "ocp/solver_summary.h"

namespace ocp {

// As SolveParametric (its arguments), with options.method ipopt or gradient_projection
// (common::InputError otherwise).
void SolveConstrainedParametric(
    const SolverOptions& options, const ProblemFamily& family, const DesignSpace& space,
    double fixed_tf, const Eigen::VectorXd& initial_coefficients,
    const std::function<std::vector<double>(const Problem&)>& output_times,
    SolverSummary* summary, ParametricSolution* out);

}  // namespace ocp
