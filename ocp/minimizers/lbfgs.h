// Projected L-BFGS in the metric of the control space (Method::kLbfgs).
//
// Unconstrained, the direction is d = -H g from the two-loop recursion over the last m pairs
// s = c_{k+1} - c_k, y = g_{k+1} - g_k, with the initial inverse Hessian
//     H0 = gamma G^-1,   gamma = max over the stored pairs of s^T y / (y^T G^-1 y),
// so H0 g is the L2 gradient of J: the quasi-Newton model starts from the right operator and
// the iteration count does not grow with the number of control intervals. The largest gamma
// rather than the newest pair's: an optimal control Hessian is G times a bulk plus a compact
// part (here the terminal penalties), each pair's gamma is an inverse Rayleigh quotient, and H0
// should be the inverse of the bulk, the smallest curvature seen, while the pairs carry the
// large eigenvalues (fewer evaluations than the newest pair's gamma, docs/benchmarks.md §11).
// Until a pair exists (and after a reset) the step is the L2 steepest descent -G^-1 g with
// first trial t0 = min(1, 1 / ||G^-1 g||_G) and a tight curvature condition c2 = min(c2, 0.1)
// (a nearly exact line minimum gives a first pair worth keeping); afterwards t0 = 1. The step
// length satisfies the strong Wolfe conditions (wolfe_line_search.h); a pair with
// s^T y <= 1e-8 |g^T s| is not stored.
//
// With bounds (two-metric projection, Bertsekas; L-BFGS-B's active set without its Cauchy
// point): the epsilon-active set A (box_constraints.h) is held at its bounds and the two-loop
// runs in the free subspace F on the pairs restricted to F, i.e. d_F = -H_FF g_F with the
// reduced pairs (Z^T s, Z^T y) and H0 = gamma (G^-1)_FF. Once the active set settles the pairs
// describe the reduced Hessian, so convergence stays superlinear. The step is the Wolfe search
// when the first trial stays in the box, else the Armijo search on the projection arc, which
// adds many bounds in one iteration (box_line_search.h).
//
// With MinimizerOptions::gauss_newton_interval > 0 and an objective that offers the
// Gauss-Newton model (Objective::GaussNewton), H0 = P^-1 of that model instead
// (gauss_newton_preconditioner.h), rebuilt with the memory cleared every that many
// iterations: between rebuilds the pairs learn what the model leaves out (the curvature of the
// dynamics and of state-dependent running terms). The first step after a rebuild is the
// Gauss-Newton step, trial length 1.
//
// A failed line search clears the memory and retries once with the steepest-descent step; a
// second failure ends the solve (kLineSearchFailure, or kEvaluationFailure when every trial
// failed to evaluate). Called by ocp::Minimize; usable directly with the same contract.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "ocp/objective/objective.h"
#include "ocp/minimizers/minimizer_options.h"
#include "ocp/solver_summary.h"

namespace ocp {

void MinimizeLbfgs(const MinimizerOptions& options, Objective* objective, Eigen::VectorXd* c,
                    SolverSummary* summary);

// The memory of a solve, oldest pair first (s = c_{k+1} - c_k, y = g_{k+1} - g_k).
struct LbfgsPairs {
  std::vector<Eigen::VectorXd> s, y;
};
// As above, starting from the memory *pairs (its newest lbfgs_memory pairs; empty: none) and
// leaving the final memory there: a solve continued on a nearby objective (ocp::Solve's accuracy
// continuation) keeps its curvature model. Pairs whose sizes do not match c throw
// common::InputError. pairs may be null.
void MinimizeLbfgs(const MinimizerOptions& options, Objective* objective, Eigen::VectorXd* c,
                    SolverSummary* summary, LbfgsPairs* pairs);

}  // namespace ocp
