#include "dae/linear_damper.h"

#include <cmath>

#include "common/input_error.h"

namespace dae {

namespace {
// d(p_i - p_j)/dq_local: at most two bodies, kept off the heap.
using PointJacobian = Eigen::Matrix<double, 2, Eigen::Dynamic, 0, 2, 6>;
}  // namespace

LinearDamper::LinearDamper(std::string name, int body_i, const Eigen::Vector2d& s_i, int body_j,
                           const Eigen::Vector2d& s_j, double damping)
    : ForceElement(std::move(name)), damping_(damping) {
  const std::string where = "force '" + this->name() + "'";
  if (!s_i.allFinite() || !s_j.allFinite()) {
    throw common::InputError(where, "attachment points must be finite");
  }
  if (!std::isfinite(damping) || damping < 0.0) {
    throw common::InputError(where, "damping must be finite and non-negative, got " +
                                std::to_string(damping));
  }
  point_i_.body = body_i;
  point_i_.s = s_i;
  point_j_.body = body_j;
  point_j_.s = s_j;
  bodies_ = LayOutTwoPoints(&point_i_, &point_j_);
}

void LinearDamper::Calc(const Eigen::VectorXd& ql, const Eigen::VectorXd& vl,
                        ForceData* data) const {
  const int n = static_cast<int>(ql.size());
  const BodyPoint* points[2] = {&point_i_, &point_j_};
  const double signs[2] = {1.0, -1.0};
  PointJacobian jd = PointJacobian::Zero(2, n);  // d(p_i - p_j)/dq_local
  PointJacobian wq = PointJacobian::Zero(2, n);  // dw/dq_local
  for (int side = 0; side < 2; ++side) {
    const BodyPoint& p = *points[side];
    if (p.grounded()) continue;
    jd.block<2, 2>(0, p.local) = signs[side] * Eigen::Matrix2d::Identity();
    jd.col(p.local + 2) = signs[side] * p.ArmDerivative(ql);
    // d(A'(theta) s omega)/dtheta = -A(theta) s omega.
    wq.col(p.local + 2) = -signs[side] * p.Arm(ql) * vl[p.local + 2];
  }
  const Eigen::Vector2d w = jd * vl;
  data->force = -damping_ * jd.transpose() * w;
  data->d_dv = -damping_ * jd.transpose() * jd;
  data->d_dq = -damping_ * jd.transpose() * wq;
  // d(J_d^T)/dtheta w: the theta rows of J_d^T rotate with the body.
  for (int side = 0; side < 2; ++side) {
    const BodyPoint& p = *points[side];
    if (p.grounded()) continue;
    data->d_dq(p.local + 2, p.local + 2) += damping_ * signs[side] * p.Arm(ql).dot(w);
  }
}


// force = -c J_d^T J_d v: d(force) = -dc J_d^T w - c ((dJ_d)^T w + J_d^T dJ_d v), w = J_d v,
// dJ_d = +-A' ds in the theta columns.
void LinearDamper::CalcNumberTangent(const Eigen::VectorXd& ql, const Eigen::VectorXd& vl,
                                     const Eigen::VectorXd& dnumbers,
                                     Eigen::VectorXd* dforce) const {
  const int n = static_cast<int>(ql.size());
  PointJacobian jd = PointJacobian::Zero(2, n), djd = PointJacobian::Zero(2, n);
  const BodyPoint* points[2] = {&point_i_, &point_j_};
  const double signs[2] = {1.0, -1.0};
  for (int side = 0; side < 2; ++side) {
    const BodyPoint& p = *points[side];
    if (p.grounded()) continue;
    jd.block<2, 2>(0, p.local) = signs[side] * Eigen::Matrix2d::Identity();
    jd.col(p.local + 2) = signs[side] * p.ArmDerivative(ql);
    djd.col(p.local + 2) =
        signs[side] * (RotationDerivative(ql[p.local + 2]) * dnumbers.segment<2>(2 * side));
  }
  const Eigen::Vector2d w = jd * vl;
  *dforce = -dnumbers[4] * jd.transpose() * w -
            damping_ * (djd.transpose() * w + jd.transpose() * (djd * vl));
}

}  // namespace dae

namespace dae {

// F = y^T force = -c a^T b with a = J_d y, b = J_d v. Only the theta column of each side of J_d
// depends on q: d/dtheta (sign A' s) = sign P, P = -A s, and d2/dtheta2 = sign Q, Q = -A' s. So
//   d2F/dtheta_s dtheta_t = -c [ delta_st sign_s (y_s Q_s^T b + v_s a^T Q_s)
//                                + sign_s sign_t (y_s v_t + y_t v_s) P_s^T P_t ],
//   d2F/dtheta_s dv_k = -c sign_s [ y_s P_s^T J_k + delta_{k theta_s} a^T P_s ],   d2F/dv2 = 0.
void LinearDamper::AddSecondOrder(const Eigen::VectorXd& ql, const Eigen::VectorXd& vl,
                                  const Eigen::VectorXd& y, Eigen::MatrixXd* hqq,
                                  Eigen::MatrixXd* hqv, Eigen::MatrixXd* hvv) const {
  const int n = static_cast<int>(ql.size());
  const BodyPoint* points[2] = {&point_i_, &point_j_};
  const double signs[2] = {1.0, -1.0};
  PointJacobian jd = PointJacobian::Zero(2, n);
  for (int side = 0; side < 2; ++side) {
    const BodyPoint& p = *points[side];
    if (p.grounded()) continue;
    jd.block<2, 2>(0, p.local) = signs[side] * Eigen::Matrix2d::Identity();
    jd.col(p.local + 2) = signs[side] * p.ArmDerivative(ql);
  }
  const Eigen::Vector2d a = jd * y, b = jd * vl;
  for (int s = 0; s < 2; ++s) {
    const BodyPoint& ps = *points[s];
    if (ps.grounded()) continue;
    const int ts = ps.local + 2;
    const Eigen::Vector2d p_s = -ps.Arm(ql), q_s = -ps.ArmDerivative(ql);
    (*hqq)(ts, ts) -= damping_ * signs[s] * (y[ts] * q_s.dot(b) + vl[ts] * a.dot(q_s));
    for (int t = 0; t < 2; ++t) {
      const BodyPoint& pt = *points[t];
      if (pt.grounded()) continue;
      const int tt = pt.local + 2;
      (*hqq)(ts, tt) -= damping_ * signs[s] * signs[t] * (y[ts] * vl[tt] + y[tt] * vl[ts]) *
                        p_s.dot(-pt.Arm(ql));
    }
    for (int k = 0; k < n; ++k) (*hqv)(ts, k) -= damping_ * signs[s] * y[ts] * p_s.dot(jd.col(k));
    (*hqv)(ts, ts) -= damping_ * signs[s] * a.dot(p_s);
  }
}

}  // namespace dae
