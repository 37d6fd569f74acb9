#include "dae/linear_spring.h"

#include <cmath>

#include "common/input_error.h"

namespace dae {

namespace {
// d(p_i - p_j)/dq_local: at most two bodies, kept off the heap.
using PointJacobian = Eigen::Matrix<double, 2, Eigen::Dynamic, 0, 2, 6>;
}  // namespace

LinearSpring::LinearSpring(std::string name, int body_i, const Eigen::Vector2d& s_i, int body_j,
                           const Eigen::Vector2d& s_j, double stiffness, double rest_length)
    : ForceElement(std::move(name)), stiffness_(stiffness), rest_length_(rest_length) {
  const std::string where = "force '" + this->name() + "'";
  if (!s_i.allFinite() || !s_j.allFinite()) {
    throw common::InputError(where, "attachment points must be finite");
  }
  if (!std::isfinite(stiffness) || stiffness < 0.0) {
    throw common::InputError(where, "stiffness must be finite and non-negative, got " +
                                std::to_string(stiffness));
  }
  if (!std::isfinite(rest_length) || rest_length < 0.0) {
    throw common::InputError(where, "rest length must be finite and non-negative, got " +
                                std::to_string(rest_length));
  }
  point_i_.body = body_i;
  point_i_.s = s_i;
  point_j_.body = body_j;
  point_j_.s = s_j;
  bodies_ = LayOutTwoPoints(&point_i_, &point_j_);
}

double LinearSpring::PotentialEnergy(const Eigen::VectorXd& ql) const {
  const Eigen::Vector2d d = point_i_.Position(ql) - point_j_.Position(ql);
  const double stretch = rest_length_ > 0.0 ? d.norm() - rest_length_ : d.norm();
  return 0.5 * stiffness_ * stretch * stretch;
}

void LinearSpring::Calc(const Eigen::VectorXd& ql, const Eigen::VectorXd& vl,
                        ForceData* data) const {
  const int n = static_cast<int>(ql.size());
  const Eigen::Vector2d d = point_i_.Position(ql) - point_j_.Position(ql);
  // g = dV/dd, hd = d2V/dd2.
  Eigen::Vector2d g;
  Eigen::Matrix2d hd;
  if (rest_length_ > 0.0) {
    const double len = d.norm();
    if (len > 0.0) {
      const Eigen::Vector2d dir = d / len;
      g = stiffness_ * (len - rest_length_) * dir;
      hd = stiffness_ * ((1.0 - rest_length_ / len) * Eigen::Matrix2d::Identity() +
                         (rest_length_ / len) * dir * dir.transpose());
    } else {
      g.setZero();
      hd = stiffness_ * Eigen::Matrix2d::Identity();
    }
  } else {
    g = stiffness_ * d;
    hd = stiffness_ * Eigen::Matrix2d::Identity();
  }

  PointJacobian jd = PointJacobian::Zero(2, n);  // dd/dq_local
  const BodyPoint* points[2] = {&point_i_, &point_j_};
  const double signs[2] = {1.0, -1.0};
  for (int side = 0; side < 2; ++side) {
    const BodyPoint& p = *points[side];
    if (p.grounded()) continue;
    jd.block<2, 2>(0, p.local) = signs[side] * Eigen::Matrix2d::Identity();
    jd.col(p.local + 2) = signs[side] * p.ArmDerivative(ql);
  }
  data->force = -jd.transpose() * g;
  data->d_dq = -jd.transpose() * hd * jd;
  // Curvature of d: d2d/dtheta_i^2 = -A_i s_i, d2d/dtheta_j^2 = +A_j s_j.
  for (int side = 0; side < 2; ++side) {
    const BodyPoint& p = *points[side];
    if (p.grounded()) continue;
    data->d_dq(p.local + 2, p.local + 2) += signs[side] * g.dot(p.Arm(ql));
  }
  data->d_dv.setZero(n, n);
}


// force = -J_d^T g(d): d(force) = -(dJ_d)^T g - J_d^T dg, with dJ_d = +-A' ds in the theta
// columns, dd = +-A ds (ds at a ground point) and dg = dk g / k + (d2V/dd2) dd - k dL0 d/|d|.
void LinearSpring::CalcNumberTangent(const Eigen::VectorXd& ql, const Eigen::VectorXd& vl,
                                     const Eigen::VectorXd& dnumbers,
                                     Eigen::VectorXd* dforce) const {
  const int n = static_cast<int>(ql.size());
  const Eigen::Vector2d d = point_i_.Position(ql) - point_j_.Position(ql);
  const double len = d.norm();
  const Eigen::Vector2d dir = len > 0.0 ? Eigen::Vector2d(d / len) : Eigen::Vector2d::Zero();
  Eigen::Vector2d g_unit;  // g / k
  Eigen::Matrix2d hd;      // d2V/dd2
  if (rest_length_ > 0.0 && len > 0.0) {
    g_unit = (len - rest_length_) * dir;
    hd = stiffness_ * ((1.0 - rest_length_ / len) * Eigen::Matrix2d::Identity() +
                       (rest_length_ / len) * dir * dir.transpose());
  } else if (rest_length_ > 0.0) {
    g_unit.setZero();
    hd = stiffness_ * Eigen::Matrix2d::Identity();
  } else {
    g_unit = d;
    hd = stiffness_ * Eigen::Matrix2d::Identity();
  }
  const Eigen::Vector2d g = stiffness_ * g_unit;
  PointJacobian jd = PointJacobian::Zero(2, n), djd = PointJacobian::Zero(2, n);
  Eigen::Vector2d dd = Eigen::Vector2d::Zero();
  const BodyPoint* points[2] = {&point_i_, &point_j_};
  const double signs[2] = {1.0, -1.0};
  for (int side = 0; side < 2; ++side) {
    const BodyPoint& p = *points[side];
    const Eigen::Vector2d ds = dnumbers.segment<2>(2 * side);
    if (p.grounded()) {
      dd += signs[side] * ds;
      continue;
    }
    const double theta = ql[p.local + 2];
    dd += signs[side] * (Rotation(theta) * ds);
    jd.block<2, 2>(0, p.local) = signs[side] * Eigen::Matrix2d::Identity();
    jd.col(p.local + 2) = signs[side] * p.ArmDerivative(ql);
    djd.col(p.local + 2) = signs[side] * (RotationDerivative(theta) * ds);
  }
  const Eigen::Vector2d dg = dnumbers[4] * g_unit + hd * dd - stiffness_ * dnumbers[5] * dir;
  *dforce = -djd.transpose() * g - jd.transpose() * dg;
}

}  // namespace dae

namespace dae {

// With d = p_i - p_j, g = dV/dd, H = d2V/dd2, K = d3V/dd3 contracted with w = J_d y, and
// F = y^T force = -sum_a y_a (d_a d)^T g:
//   d2F/dq_b dq_c = -[ sum_a y_a (d_abc d)^T g + Y_b^T H J_c + Y_c^T H J_b
//                      + w^T H d_bc d + J_b^T K J_c ],   Y_b = sum_a y_a d_ab d,
// where only d_{theta theta} d = -sign A s and d_{theta theta theta} d = -sign A' s are non-zero
// per side, and K = k L0 / |d|^2 [w dir^T + dir w^T + (w.dir) I - 3 (w.dir) dir dir^T]
// (zero for L0 = 0, and set to zero at the singular |d| = 0).
void LinearSpring::AddSecondOrder(const Eigen::VectorXd& ql, const Eigen::VectorXd& vl,
                                  const Eigen::VectorXd& y, Eigen::MatrixXd* hqq,
                                  Eigen::MatrixXd* hqv, Eigen::MatrixXd* hvv) const {
  const int n = static_cast<int>(ql.size());
  const Eigen::Vector2d d = point_i_.Position(ql) - point_j_.Position(ql);
  Eigen::Vector2d g = stiffness_ * d;
  Eigen::Matrix2d hd = stiffness_ * Eigen::Matrix2d::Identity();
  Eigen::Vector2d dir = Eigen::Vector2d::Zero();
  double len = d.norm();
  const bool with_rest = rest_length_ > 0.0 && len > 0.0;
  if (rest_length_ > 0.0) g.setZero();
  if (with_rest) {
    dir = d / len;
    g = stiffness_ * (len - rest_length_) * dir;
    hd = stiffness_ * ((1.0 - rest_length_ / len) * Eigen::Matrix2d::Identity() +
                       (rest_length_ / len) * dir * dir.transpose());
  }
  PointJacobian jd = PointJacobian::Zero(2, n);  // dd/dq_local
  PointJacobian yd = PointJacobian::Zero(2, n);  // Y_b
  const BodyPoint* points[2] = {&point_i_, &point_j_};
  const double signs[2] = {1.0, -1.0};
  for (int side = 0; side < 2; ++side) {
    const BodyPoint& p = *points[side];
    if (p.grounded()) continue;
    jd.block<2, 2>(0, p.local) = signs[side] * Eigen::Matrix2d::Identity();
    jd.col(p.local + 2) = signs[side] * p.ArmDerivative(ql);
    yd.col(p.local + 2) = -signs[side] * p.Arm(ql) * y[p.local + 2];
  }
  const Eigen::Vector2d w = jd * y;
  Eigen::Matrix2d k = Eigen::Matrix2d::Zero();
  if (with_rest) {
    const double wd = w.dot(dir);
    k = stiffness_ * rest_length_ / (len * len) *
        (w * dir.transpose() + dir * w.transpose() + wd * Eigen::Matrix2d::Identity() -
         3.0 * wd * dir * dir.transpose());
  }
  Eigen::MatrixXd h = yd.transpose() * hd * jd;
  h += h.transpose().eval();
  h += jd.transpose() * k * jd;
  for (int side = 0; side < 2; ++side) {
    const BodyPoint& p = *points[side];
    if (p.grounded()) continue;
    const int th = p.local + 2;
    h(th, th) += -signs[side] * p.ArmDerivative(ql).dot(g) * y[th] -
                 signs[side] * w.dot(hd * p.Arm(ql));
  }
  *hqq -= h;
}

}  // namespace dae
