#include "dae/translational_joint.h"

#include <cmath>

#include "common/input_error.h"

namespace dae {

TranslationalJoint::TranslationalJoint(std::string name, int body_i, const Eigen::Vector2d& s_i,
                                       const Eigen::Vector2d& d_i, int body_j,
                                       const Eigen::Vector2d& s_j, double angle_offset)
    : Constraint(std::move(name)), angle_offset_(angle_offset) {
  const std::string where = "joint '" + this->name() + "'";
  if (!s_i.allFinite() || !s_j.allFinite() || !d_i.allFinite() || !std::isfinite(angle_offset)) {
    throw common::InputError(where, "points, axis and angle offset must be finite");
  }
  const double length = d_i.norm();
  if (!(length > 0.0)) throw common::InputError(where, "axis direction must be non-zero");
  normal_i_ = Eigen::Vector2d(-d_i.y(), d_i.x()) / length;
  point_i_.body = body_i;
  point_i_.s = s_i;
  point_j_.body = body_j;
  point_j_.s = s_j;
  bodies_ = LayOutTwoPoints(&point_i_, &point_j_);
}

void TranslationalJoint::Calc(const Eigen::VectorXd& ql, ConstraintData* data) const {
  const int n = static_cast<int>(ql.size());
  const BodyPoint& pi = point_i_;
  const BodyPoint& pj = point_j_;
  const double th_i = pi.Theta(ql);
  const Eigen::Vector2d u = Rotation(th_i) * normal_i_;
  const Eigen::Vector2d du = RotationDerivative(th_i) * normal_i_;  // du/dtheta_i
  const Eigen::Vector2d e = pj.Position(ql) - pi.Position(ql);

  data->phi.resize(2);
  data->phi[0] = u.dot(e);
  data->phi[1] = pi.Theta(ql) - pj.Theta(ql) - angle_offset_;
  data->jac.setZero(2, n);
  data->hess.resize(2);
  for (auto& h : data->hess) h.setZero(n, n);
  Eigen::MatrixXd& h = data->hess[0];

  if (!pi.grounded()) {
    const int o = pi.local;
    data->jac.block<1, 2>(0, o) = -u.transpose();
    data->jac(0, o + 2) = du.dot(e) - u.dot(pi.ArmDerivative(ql));
    data->jac(1, o + 2) = 1.0;
    h.block<2, 1>(o, o + 2) = -du;
    h.block<1, 2>(o + 2, o) = -du.transpose();
    // u'' = -u, p_i'' = -A_i s_i, u' . p_i' = n_i . s_i (A' is A times a rotation by 90 deg).
    h(o + 2, o + 2) = -u.dot(e) - 2.0 * du.dot(pi.ArmDerivative(ql)) + u.dot(pi.Arm(ql));
  }
  if (!pj.grounded()) {
    const int o = pj.local;
    data->jac.block<1, 2>(0, o) = u.transpose();
    data->jac(0, o + 2) = u.dot(pj.ArmDerivative(ql));
    data->jac(1, o + 2) = -1.0;
    h(o + 2, o + 2) = -u.dot(pj.Arm(ql));
  }
  if (!pi.grounded() && !pj.grounded()) {
    const int oi = pi.local, oj = pj.local;
    h.block<2, 1>(oj, oi + 2) = du;
    h.block<1, 2>(oi + 2, oj) = du.transpose();
    h(oi + 2, oj + 2) = h(oj + 2, oi + 2) = du.dot(pj.ArmDerivative(ql));
  }
}

}  // namespace dae

namespace dae {

namespace {
// Adds value * w * y[a] to out(b, c) for every distinct ordering (a, b, c) of a symmetric
// third-derivative entry.
void AddSymmetric3(int i, int j, int k, double value, const Eigen::VectorXd& y,
                   Eigen::MatrixXd* out) {
  const int perms[6][3] = {{i, j, k}, {i, k, j}, {j, i, k}, {j, k, i}, {k, i, j}, {k, j, i}};
  for (int p = 0; p < 6; ++p) {
    bool seen = false;
    for (int q = 0; q < p; ++q)
      seen = seen || (perms[q][0] == perms[p][0] && perms[q][1] == perms[p][1] &&
                      perms[q][2] == perms[p][2]);
    if (!seen) (*out)(perms[p][1], perms[p][2]) += value * y[perms[p][0]];
  }
}
}  // namespace

// Third derivatives of Phi1 = u(theta_i)^T (p_j - p_i) (Phi2 is linear), with u'' = -u,
// A'' = -A and u^T A_i' s_i = n_i^T R90 s_i constant:
//   d3/dr_i dtheta_i^2 = u,  d3/dr_j dtheta_i^2 = -u,  d3/dtheta_i^3 = -u'^T e + u^T A_i' s_i,
//   d3/dtheta_i^2 dtheta_j = -u^T A_j' s_j,  d3/dtheta_i dtheta_j^2 = -u'^T A_j s_j,
//   d3/dtheta_j^3 = -u^T A_j' s_j.
void TranslationalJoint::AddThirdOrder(const Eigen::VectorXd& ql, const Eigen::VectorXd& w,
                                       const Eigen::VectorXd& y, Eigen::MatrixXd* out) const {
  const double w1 = w[0];
  if (w1 == 0.0) return;
  const BodyPoint& pi = point_i_;
  const BodyPoint& pj = point_j_;
  const Eigen::Vector2d u = Rotation(pi.Theta(ql)) * normal_i_;
  const Eigen::Vector2d du = RotationDerivative(pi.Theta(ql)) * normal_i_;
  const Eigen::Vector2d e = pj.Position(ql) - pi.Position(ql);
  Eigen::MatrixXd t = Eigen::MatrixXd::Zero(out->rows(), out->cols());
  if (!pi.grounded()) {
    const int o = pi.local;
    for (int d = 0; d < 2; ++d) AddSymmetric3(o + d, o + 2, o + 2, u[d], y, &t);
    AddSymmetric3(o + 2, o + 2, o + 2, -du.dot(e) + u.dot(pi.ArmDerivative(ql)), y, &t);
  }
  if (!pj.grounded()) {
    const int o = pj.local;
    AddSymmetric3(o + 2, o + 2, o + 2, -u.dot(pj.ArmDerivative(ql)), y, &t);
  }
  if (!pi.grounded() && !pj.grounded()) {
    const int oi = pi.local, oj = pj.local;
    for (int d = 0; d < 2; ++d) AddSymmetric3(oj + d, oi + 2, oi + 2, -u[d], y, &t);
    AddSymmetric3(oi + 2, oi + 2, oj + 2, -u.dot(pj.ArmDerivative(ql)), y, &t);
    AddSymmetric3(oi + 2, oj + 2, oj + 2, -du.dot(pj.Arm(ql)), y, &t);
  }
  *out += w1 * t;
}

}  // namespace dae
