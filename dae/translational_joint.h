// Translational (prismatic) joint, Sohoni-Haug eqs. 2.13 and 2.16. Body i carries an axis through
// its body-fixed point s_i with body-fixed direction d_i (normalised here); body j carries the
// point s_j, which must stay on that axis, and the two bodies may not rotate relative to each
// other. Either body may be kGround (ground coordinates, theta = 0). With n_i = d_i rotated by
// +90 degrees, u = A(theta_i) n_i the world normal of the axis and p = r + A(theta) s:
//
//     Phi1 = u^T (p_j - p_i)                               (signed distance of p_j from the axis)
//     Phi2 = theta_i - theta_j - angle_offset              (no relative rotation)
//
// angle_offset is the constant relative angle theta_i0 - theta_j0 the joint keeps.
// Multipliers, with M q'' - Phi_q^T lambda = f:
//   "fn": the normal force that body i exerts on body j, along u, applied at p_j (body i feels
//         -fn u at the same world point);
//   "m":  the constraint moment that body j exerts on body i (body j feels -m).
// Second derivatives (e = p_j - p_i, A' = dA/dtheta, only the non-zero ones):
//   d2Phi1/dr_i dtheta_i = -A_i' n_i,  d2Phi1/dr_j dtheta_i = A_i' n_i,
//   d2Phi1/dtheta_i^2 = -u^T e - n_i^T s_i,  d2Phi1/dtheta_i dtheta_j = (A_i' n_i)^T A_j' s_j,
//   d2Phi1/dtheta_j^2 = -u^T A_j s_j;  Phi2 is linear.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "dae/body_point.h"
#include "dae/constraint.h"

namespace dae {

class TranslationalJoint : public Constraint {
 public:
  TranslationalJoint(std::string name, int body_i, const Eigen::Vector2d& s_i,
                     const Eigen::Vector2d& d_i, int body_j, const Eigen::Vector2d& s_j,
                     double angle_offset = 0.0);

  int size() const override { return 2; }
  std::vector<int> bodies() const override { return bodies_; }
  std::vector<std::string> multiplier_suffixes() const override { return {"fn", "m"}; }
  void Calc(const Eigen::VectorXd& ql, ConstraintData* data) const override;
  void AddThirdOrder(const Eigen::VectorXd& ql, const Eigen::VectorXd& w, const Eigen::VectorXd& y,
                     Eigen::MatrixXd* out) const override;

 private:
  BodyPoint point_i_, point_j_;
  Eigen::Vector2d normal_i_;  // n_i, body-fixed unit normal of the axis
  double angle_offset_;
  std::vector<int> bodies_;
};

}  // namespace dae
