// A path constraint's function at one point of the motion as a function of the state and the
// control there (docs/constrained-control.md §6.2):
//
//     h(q, v, u) = g(t, q, v, lambda(q, v, u), u),
//
// lambda the augmented system's multipliers (augmented_system.h), the ones the adjoint and the
// running cost use. Its gradient: h_q = g_q + lambda_q^T g_lambda, h_v likewise, and the
// direct part h_u = g_u + lambda_u^T g_lambda; lambda_q, lambda_v, lambda_u by central
// differences of the augmented system (it has first derivatives of the model only; lambda is
// affine in u, so lambda_u is exact up to rounding). h_q and h_v become the terminal conditions
// of the point's adjoint (AdjointSolver::SolveFrom), h_u multiplies the basis functions at t.
#pragma once

#include <Eigen/Core>

#include "ocp/adjoint/augmented_system.h"
#include "ocp/problem/constraint_terms.h"

namespace ocp {

struct PointGradient {
  Eigen::VectorXd h_q, h_v, h_u;
};

// h at (t, q, v, u), and its gradient when `gradient` is non-null (relative step `step` of the
// central differences, times max(1, |x_j|)).
double EvaluatePointFunction(const PointFunction& g, AugmentedSystem* augmented, double t,
                             const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                             const Eigen::VectorXd& u, PointGradient* gradient,
                             double step = 1e-6);

}  // namespace ocp
