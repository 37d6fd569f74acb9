// Suh's forward-backward sweep (Method::kSweep): integrate the state forward, the adjoint
// backward, and move the control against the stationarity residual with a relaxation omega,
//     u <- u - omega (g_u - p_q^T f_u),   in coefficients   c <- T(c) = P(c - omega r(c)),
//     r(c) = m o G^-1 (m o dJ/dc),
// where G^-1 dJ/dc is the L2 projection of the residual onto the control basis, the mask m
// drops the components held at a bound by the gradient (FreeMask, box_constraints.h) and P
// projects onto the bounds. Every trial point is one forward and one backward solve.
//
// The plain sweep is a fixed-point iteration whose error contracts by |1 - omega lambda| per
// mode (lambda the eigenvalues of G^-1 d2J/dc2, the L2 Hessian): slow for any spread of
// lambda, and for omega > 2 / lambda_max not at all (SM-1c: lambda ~ 2, omega = 1). Two changes,
// both optional (minimizer_options.h):
//
//  * Anderson acceleration, type II (Walker & Ni, SIAM J. Numer. Anal. 49, 2011), mixing
//    beta = omega, memory m: from the last steps dx_i = c_{i+1} - c_i and gradient changes
//    dg_i, restricted to the current free set (dX_i = m o dx_i, dR_i = m o G^-1 (m o dg_i)),
//        gamma = argmin || r_k - dR gamma ||,   c_{k+1} = P(c_k - omega r_k - (dX - omega dR) gamma)
//    in the stationarity norm ||r||^2 = (m o g)^T r (the G metric of the L2 residual), solved by
//    twice-iterated modified Gram-Schmidt from the newest column back; a column nearly in the
//    span of the newer ones is dropped with all older ones. On a quadratic this is GMRES on the
//    free subspace followed by one relaxed sweep, so it converges like a Krylov method whatever
//    omega (as long as the sweep itself is not expanding much). Safeguard: the accelerated
//    point is accepted when it lowers J (or, within line_search_cost_noise of J, lowers the
//    stationarity norm); otherwise the history is cleared and the plain sweep is tried.
//  * Adaptive relaxation: the first trial changes no coefficient by more than
//    max(1, max_k |c_k|) (no wild first control for the integrator to grind through); the first
//    accepted plain sweep s = -omega r measures the curvature kappa = s^T (g' - g) / ||s||^2 of J
//    along r, and omega becomes min(sweep_relaxation, 1 / kappa) (the line minimiser of the
//    quadratic model); omega grows by 1.5 up to sweep_relaxation after every plain sweep
//    accepted at once, and a rejected plain sweep cuts omega to the minimiser of the quadratic
//    through J(0), J'(0) = -||r||^2 and J(omega), within [0.01, 0.5] omega (halving needs
//    log2(omega kappa) trials).
//
// Safeguard of the plain sweep: when the trial raises J (or the evaluation fails)
// it is rejected and omega halved (cut, above), up to sweep_max_halvings times per iteration;
// past time_limit_seconds the solve ends with the last accepted point (kTimeLimit). Stops on the
// same tests as the other methods (minimizer_options.h).
#pragma once

#include <Eigen/Core>

#include "ocp/objective/objective.h"
#include "ocp/minimizers/minimizer_options.h"
#include "ocp/solver_summary.h"

namespace ocp {

void MinimizeSweep(const MinimizerOptions& options, Objective* objective, Eigen::VectorXd* c,
                   SolverSummary* summary);

}  // namespace ocp
