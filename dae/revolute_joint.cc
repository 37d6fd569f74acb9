#include "dae/revolute_joint.h"

#include <cmath>

#include "dae/input_error.h"

namespace dae {

RevoluteJoint::RevoluteJoint(std::string name, int body_i, const Eigen::Vector2d& s_i, int body_j,
                             const Eigen::Vector2d& s_j)
    : Constraint(std::move(name)) {
  if (!s_i.allFinite() || !s_j.allFinite()) {
    throw InputError("joint '" + this->name() + "'", "attachment points must be finite");
  }
  point_i_.body = body_i;
  point_i_.s = s_i;
  point_j_.body = body_j;
  point_j_.s = s_j;
  bodies_ = LayOutTwoPoints(&point_i_, &point_j_);
}

void RevoluteJoint::Calc(const Eigen::VectorXd& ql, ConstraintData* data) const {
  const int n = static_cast<int>(ql.size());
  data->phi = point_i_.Position(ql) - point_j_.Position(ql);
  data->jac.setZero(2, n);
  data->hess.resize(2);
  for (auto& h : data->hess) h.setZero(n, n);
  // Body i enters with +, body j with -.
  const BodyPoint* points[2] = {&point_i_, &point_j_};
  const double signs[2] = {1.0, -1.0};
  for (int side = 0; side < 2; ++side) {
    const BodyPoint& p = *points[side];
    if (p.grounded()) continue;
    const double sign = signs[side];
    const int o = p.local;
    data->jac.block<2, 2>(0, o) = sign * Eigen::Matrix2d::Identity();
    data->jac.col(o + 2) = sign * p.ArmDerivative(ql);
    const Eigen::Vector2d curvature = -sign * p.Arm(ql);
    for (int r = 0; r < 2; ++r) data->hess[r](o + 2, o + 2) = curvature[r];
  }
}

}  // namespace dae
