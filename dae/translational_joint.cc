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
