// Truncated Newton with a line search (Method::kNewtonCg; Nocedal & Wright Algorithm 7.1).
//
// Each iteration solves H_FF p = -g_F approximately by conjugate gradients preconditioned with
// G^-1 (so CG runs in the L2 metric of the control space: for an optimal control Hessian
// G + (compact part), the preconditioned operator is identity plus a compact operator and CG
// needs few iterations, independent of the number of control intervals). CG stops when
//     ||r||_{G^-1} <= eta ||g_F||_{G^-1},   eta = min(newton_cg_max_forcing, ||g|| / ||g_0||),
// (with differenced products eta >= max(10 h, line_search_cost_noise / h), their accuracy;
// and never below 0.5 gradient_tolerance max(1, |J|), where the step already converges),
// at negative curvature (p so far, or the preconditioned steepest descent -G^-1 g on the first
// CG iteration), or after newton_cg_max_cg_iterations. The step t along p starts at 1 and
// satisfies the strong Wolfe conditions (box_line_search.h); bounds are handled as in
// lbfgsb.h (epsilon-active set held, CG in the free subspace, projection arc).
//
// Hessian-vector products: Objective::HessianVectorProduct when it returns true; otherwise
// differences of adjoint gradients (SolverOptions::newton_cg_difference_step,
// newton_cg_central_differences), one (forward) or two (central) Evaluate calls per product.
#pragma once

#include <Eigen/Core>

#include "ocp/objective.h"
#include "ocp/solver_options.h"
#include "ocp/solver_summary.h"

namespace ocp {

void MinimizeNewtonCg(const SolverOptions& options, Objective* objective, Eigen::VectorXd* c,
                      SolverSummary* summary);

}  // namespace ocp
