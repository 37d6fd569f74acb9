// Suh's forward-backward sweep (Method::kSweep): integrate the state forward, the adjoint
// backward, and move the control against the stationarity residual with a relaxation omega,
//     u <- u - omega (g_u - p_q^T f_u),   in coefficients   c <- P(c - omega G^-1 dJ/dc_F),
// where G^-1 dJ/dc is the L2 projection of the residual onto the control basis and dJ/dc_F
// drops the components held at a bound by the gradient (box_constraints.h); P projects onto
// the bounds. Safeguard: when the new J is larger than the old (or the evaluation fails) the
// step is rejected and omega halved, up to sweep_max_halvings times per iteration; the halved
// omega is kept for the following iterations. Each trial is one forward and one backward solve.
// Stops on the same tests as the other methods (solver_options.h).
#pragma once

#include <Eigen/Core>

#include "ocp/objective.h"
#include "ocp/solver_options.h"
#include "ocp/solver_summary.h"

namespace ocp {

void MinimizeSweep(const SolverOptions& options, Objective* objective, Eigen::VectorXd* c,
                   SolverSummary* summary);

}  // namespace ocp
