// Truncated Newton with a trust region (Method::kNewtonCg; Steihaug-Toint CG, Nocedal & Wright
// Algorithm 7.2, in the metric of the control space).
//
// Each iteration solves H_FF p = -g_F approximately by conjugate gradients preconditioned with
// M = G^-1 (so CG runs in the L2 metric of the control space: for an optimal control Hessian
// G + (compact part) the preconditioned operator is identity plus a compact operator and CG
// needs few iterations, independent of the number of control intervals). CG stops when
//     ||r||_{G^-1} <= eta ||g_F||_{G^-1},   eta = min(newton_cg_max_forcing, ||g|| / ||g_0||),
// (with differenced products eta >= max(10 h, line_search_cost_noise / h), their accuracy;
// and never below 0.5 gradient_tolerance max(1, |J|), where the step already converges),
// when the iterate leaves the trust region ||p||_G <= Delta (the G-norm comes from the CG
// recurrences; G itself is never formed), at negative curvature (followed to the boundary),
// or after newton_cg_max_cg_iterations.
//
// The step is accepted when J decreases by at least 1e-4 of the decrease the quadratic model
// predicts; below 1/4 of it the radius shrinks to ||p|| / 4 and the step is cut back on the
// stored CG path (no new products), above 3/4 with ||p|| = Delta it doubles. The first radius
// is 10 lengths of the first Cauchy step. Within the noise of J (line_search_cost_noise) the
// ratio is meaningless and a step that does not raise J measurably is taken. A failed
// evaluation counts as a rejection. Bounds as in lbfgsb.h: the epsilon-active set is held, CG
// runs in the free subspace, and a step that leaves the box goes to the Armijo search on the
// projection arc (box_line_search.h). IterationRecord::step_size holds the radius used.
//
// Hessian-vector products: Objective::HessianVectorProduct when it returns true; otherwise
// differences of adjoint gradients (MinimizerOptions::newton_cg_difference_step,
// newton_cg_central_differences), one (forward) or two (central) Evaluate calls per product.
#pragma once

#include <Eigen/Core>

#include "ocp/objective/objective.h"
#include "ocp/minimizers/minimizer_options.h"
#include "ocp/solver_summary.h"

namespace ocp {

void MinimizeNewtonCg(const MinimizerOptions& options, Objective* objective, Eigen::VectorXd* c,
                      SolverSummary* summary);

}  // namespace ocp
