// Consistent values of the adjoint at the final time and at control breakpoints
// (docs/design.md §4.2, §4.3).
//
// From the boundary term of the Lagrangian, h_q dq + h_v dv + a_q^T dq + a_v^T M dv = 0 for all
// admissible variations (G dq = 0, G dv + Gv_q dq = 0, G = Phi_q, Gv_q = (Phi_q v)_q = Phidot_q):
//
//   TC1:  [ M  -G^T ] [ a_v ]   [ b_v        ]
//         [ G   0   ] [ nu1 ] = [ g_lambda^T ]          M a_v = b_v + G^T nu1
//   TC2:  a_q = b_q + Gv_q^T nu1 + G^T nu2, nu2 such that the velocity-level adjoint
//         constraint holds:  kGGL:    G a_q = 0;
//                            kIndex3: d/dt (G a_v - g_lambda^T) = 0, i.e.
//              Gv_q a_v + G M^-1 (-a_q - f_v^T a_v + g_v^T) - d/dt g_lambda^T = 0.
//
// At tf, b_q = -h_q^T and b_v = -h_v^T. At a breakpoint t_b, integrating backward, b_q = a_q(t_b+)
// and b_v = M a_v(t_b+) (the right-limit values), and all forward quantities are the left limits
// (u, lambda, lambda' on the earlier segment): a(t_b-) starts the earlier segment.
//
// The algebraic parts and the derivatives follow from the differentiated adjoint constraints:
//   kGGL:    G M^-1 G^T a_mu     = d/dt g_lambda^T - Gv_q a_v - G M^-1 (-a_q - f_v^T a_v + g_v^T)
//            G G^T a_lambda      = -Gv_q a_q - G (K^T a_v + Gv_q^T a_mu + g_q^T)
//   kIndex3: a_lambda is determined only at the acceleration level, d/dt of the velocity-level
//            condition: G M^-1 G^T a_lambda = d/dt psi |_(a_lambda = 0), by a central
//            difference (IndexThreeMultiplierAdjoint; first derivatives of the model only).
// with a_q' and a_v' from FB_q = 0 and FB_v = 0 (adjoint_dae.h). d/dt g_lambda = W lambda' needs
// lambda' of the forward solution: a central difference of the augmented-system lambda(q, v, u)
// (Suh eq. 4.15) along (v, v', u') — first derivatives of the model only.
#pragma once

#include <string>

#include <Eigen/Core>

#include "dae/descriptor_model.h"
#include "ocp/adjoint/adjoint_dae.h"
#include "ocp/problem/cost_terms.h"

namespace ocp {

// The forward solution at one time, as one-sided limits on segment `segment`.
struct ForwardPoint {
  double t = 0.0;
  Eigen::VectorXd q, v, lambda, u, u_dot;
};

// How the adjoint values at tf and at breakpoints are obtained. Only kConsistent is right; the
// others exist to measure what it buys:
//  kNone:      naive transversality at tf (M a_v = -h_v^T, a_q = -h_q^T, Suh eq. 3.30) and
//              a(t_b-) = a(t_b+) at breakpoints. Generally inconsistent with the adjoint
//              constraints, which IDAS answers with an error-test failure (or, where no
//              constraint is violated, e.g. GGL with piecewise-linear u, is harmless).
//  kEuclidean: the same values moved onto the adjoint constraints by the smallest Euclidean
//              change (a_v += G^T (G G^T)^-1 (g_lambda^T - G a_v), a_q by the velocity-level
//              condition without the Phidot_q^T nu1 term): consistent, so IDAS integrates it,
//              but along the wrong directions (M and the admissible variations ignored), so the
//              gradient is wrong.
enum class AdjointProjection { kConsistent, kEuclidean, kNone };

struct ProjectedAdjoint {
  Eigen::VectorXd a;      // [a_q, a_v, a_lambda (, a_mu)]
  Eigen::VectorXd a_dot;  // its time derivative (algebraic parts 0)
  Eigen::VectorXd nu1, nu2;
  // max |G a_v - g_lambda^T| and of the velocity-level constraint after the projection.
  double position_residual = 0.0;
  double velocity_residual = 0.0;
};

class AdjointProjector {
 public:
  // dae is used for its blocks and cost gradient (its forward point is overwritten).
  explicit AdjointProjector(AdjointDae* dae);

  // b_q = -h_q^T, b_v = -h_v^T at x = forward state at tf.
  void Terminal(const ForwardPoint& x, const Eigen::VectorXd& h_q, const Eigen::VectorXd& h_v,
                AdjointProjection projection, ProjectedAdjoint* out);
  // a(t_b-) from a_plus = a(t_b+), x_left = forward state at t_b on the earlier segment.
  void Breakpoint(const ForwardPoint& x_left, const Eigen::VectorXd& a_plus,
                  AdjointProjection projection, ProjectedAdjoint* out);

  // lambda' along the forward solution through x (central difference, step `time_step`).
  Eigen::VectorXd LambdaRate(const ForwardPoint& x);
  // d/dt g_lambda^T of the cost along the forward solution through x.
  Eigen::VectorXd GradientRate(const ForwardPoint& x);
  double time_step = 1e-5;
  // Index 3: the velocity-level adjoint residual
  //   psi = Gv_q a_v + G M^-1 (-a_q - f_v^T a_v + g_v^T) - d/dt g_lambda^T
  // and a_lambda from d/dt psi = 0 (central difference with step acceleration_step).
  Eigen::VectorXd VelocityLevelResidual(const ForwardPoint& x, const Eigen::VectorXd& a_q,
                                        const Eigen::VectorXd& a_v);
  Eigen::VectorXd IndexThreeMultiplierAdjoint(const ForwardPoint& x, const Eigen::VectorXd& a_q,
                                              const Eigen::VectorXd& a_v);
  double acceleration_step = 1e-4;

 private:
  void Project(const ForwardPoint& x, const Eigen::VectorXd& b_q, const Eigen::VectorXd& b_v,
               AdjointProjection projection, ProjectedAdjoint* out);

  AdjointDae* dae_;
};

}  // namespace ocp
