// Revolute (pin) joint between point s_i of body i and point s_j of body j (Sohoni-Haug eq. 2.10):
//
//     Phi = r_i + A(theta_i) s_i - r_j - A(theta_j) s_j = 0        (2 equations)
//
// s_i, s_j are body-fixed coordinates relative to the centre of mass. Either body may be kGround;
// its point is then a fixed ground point. With M q'' - Phi_q^T lambda = f the multipliers
// {"fx", "fy"} are the x and y components of the force that body j exerts on body i at the pin
// (body j feels the opposite).
//
// Jacobian: d/dq_i = [I2, A'(theta_i) s_i], d/dq_j = -[I2, A'(theta_j) s_j]; the only second
// derivatives are d2/dtheta_i^2 = -A(theta_i) s_i and d2/dtheta_j^2 = +A(theta_j) s_j.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "dae/body_point.h"
#include "dae/constraint.h"

namespace dae {

class RevoluteJoint : public Constraint {
 public:
  RevoluteJoint(std::string name, int body_i, const Eigen::Vector2d& s_i, int body_j,
                const Eigen::Vector2d& s_j);

  int size() const override { return 2; }
  std::vector<int> bodies() const override { return bodies_; }
  std::vector<std::string> multiplier_suffixes() const override { return {"fx", "fy"}; }
  void Calc(const Eigen::VectorXd& ql, ConstraintData* data) const override;
  void CalcFirstOrder(const Eigen::VectorXd& ql, ConstraintData* data) const override;
  // Only d3 Phi / dtheta^3 = -A'(theta) s (per side, signed) is non-zero.
  void AddThirdOrder(const Eigen::VectorXd& ql, const Eigen::VectorXd& w, const Eigen::VectorXd& y,
                     Eigen::MatrixXd* out) const override;
  // Numbers: [s_i.x, s_i.y, s_j.x, s_j.y].
  int num_numbers() const override { return 4; }
  void CalcNumberTangent(const Eigen::VectorXd& ql, const Eigen::VectorXd& dnumbers,
                         Eigen::VectorXd* dphi, Eigen::MatrixXd* djac) const override;

  const BodyPoint& point_i() const { return point_i_; }
  const BodyPoint& point_j() const { return point_j_; }

 private:
  // phi, jac and, when hess is non-null, the curvature entries (one sin/cos per body).
  void Evaluate(const Eigen::VectorXd& ql, ConstraintData* data, bool hessians) const;
  BodyPoint point_i_, point_j_;
  std::vector<int> bodies_;
};

}  // namespace dae
