#include "dae/revolute_joint.h"

#include <cmath>

#include "common/input_error.h"

namespace dae {

RevoluteJoint::RevoluteJoint(std::string name, int body_i, const Eigen::Vector2d& s_i, int body_j,
                             const Eigen::Vector2d& s_j)
    : Constraint(std::move(name)) {
  if (!s_i.allFinite() || !s_j.allFinite()) {
    throw common::InputError("joint '" + this->name() + "'", "attachment points must be finite");
  }
  point_i_.body = body_i;
  point_i_.s = s_i;
  point_j_.body = body_j;
  point_j_.s = s_j;
  bodies_ = LayOutTwoPoints(&point_i_, &point_j_);
}

void RevoluteJoint::Calc(const Eigen::VectorXd& ql, ConstraintData* data) const {
  Evaluate(ql, data, true);
}

void RevoluteJoint::CalcFirstOrder(const Eigen::VectorXd& ql, ConstraintData* data) const {
  Evaluate(ql, data, false);
}

void RevoluteJoint::Evaluate(const Eigen::VectorXd& ql, ConstraintData* data,
                             bool hessians) const {
  const int n = static_cast<int>(ql.size());
  // Same sizes on every call: no allocation after the first.
  data->phi.resize(2);
  data->phi.setZero();
  data->jac.setZero(2, n);
  if (hessians) {
    data->hess.resize(2);
    for (auto& h : data->hess) h.setZero(n, n);
  }
  // Body i enters with +, body j with -.
  const BodyPoint* points[2] = {&point_i_, &point_j_};
  const double signs[2] = {1.0, -1.0};
  for (int side = 0; side < 2; ++side) {
    const BodyPoint& p = *points[side];
    const double sign = signs[side];
    if (p.grounded()) {
      data->phi.noalias() += sign * p.s;
      continue;
    }
    const int o = p.local;
    const double c = std::cos(ql[o + 2]), sn = std::sin(ql[o + 2]);
    const Eigen::Vector2d arm(c * p.s.x() - sn * p.s.y(), sn * p.s.x() + c * p.s.y());  // A s
    const Eigen::Vector2d darm(-arm.y(), arm.x());  // A' s: A s rotated by 90 degrees
    data->phi.noalias() += sign * (ql.segment<2>(o) + arm);
    data->jac(0, o) = sign;
    data->jac(1, o + 1) = sign;
    data->jac.col(o + 2) = sign * darm;
    if (hessians)
      for (int r = 0; r < 2; ++r) data->hess[r](o + 2, o + 2) = -sign * arm[r];
  }
}


// phi and the theta columns of the Jacobian are linear in the points: d phi = +-A ds (ds for a
// ground point), d jac(:, theta) = +-A' ds.
void RevoluteJoint::CalcNumberTangent(const Eigen::VectorXd& ql, const Eigen::VectorXd& dnumbers,
                                      Eigen::VectorXd* dphi, Eigen::MatrixXd* djac) const {
  dphi->setZero(2);
  djac->setZero(2, ql.size());
  const BodyPoint* points[2] = {&point_i_, &point_j_};
  const double signs[2] = {1.0, -1.0};
  for (int side = 0; side < 2; ++side) {
    const BodyPoint& p = *points[side];
    const Eigen::Vector2d ds = dnumbers.segment<2>(2 * side);
    if (p.grounded()) {
      *dphi += signs[side] * ds;
      continue;
    }
    const double theta = ql[p.local + 2];
    *dphi += signs[side] * (Rotation(theta) * ds);
    djac->col(p.local + 2) += signs[side] * (RotationDerivative(theta) * ds);
  }
}

}  // namespace dae

namespace dae {

void RevoluteJoint::AddThirdOrder(const Eigen::VectorXd& ql, const Eigen::VectorXd& w,
                                  const Eigen::VectorXd& y, Eigen::MatrixXd* out) const {
  const BodyPoint* points[2] = {&point_i_, &point_j_};
  const double signs[2] = {1.0, -1.0};
  for (int side = 0; side < 2; ++side) {
    const BodyPoint& p = *points[side];
    if (p.grounded()) continue;
    const int th = p.local + 2;
    // d3 Phi / dtheta^3 = d(-sign A s)/dtheta = -sign A' s.
    (*out)(th, th) -= signs[side] * w.dot(p.ArmDerivative(ql)) * y[th];
  }
}

}  // namespace dae
