// Point-to-point linear viscous damper between point s_i of body i and point s_j of body j
// (either may be kGround). It resists the relative velocity of the two points,
//
//     w = pdot_i - pdot_j = J_d(q) v,     force on p_i  F = -c w,   body j receives -F at p_j,
//
// so Q = -c J_d^T J_d v (J_d as for LinearSpring: theta columns A'(theta) s). Dissipated power
// c |w|^2 >= 0; no potential energy. f_v = -c J_d^T J_d; f_q comes from the rotation of the
// attachment points (J_d depends on theta).
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "dae/body_point.h"
#include "dae/force_element.h"

namespace dae {

class LinearDamper : public ForceElement {
 public:
  LinearDamper(std::string name, int body_i, const Eigen::Vector2d& s_i, int body_j,
               const Eigen::Vector2d& s_j, double damping);

  std::vector<int> bodies() const override { return bodies_; }
  double PotentialEnergy(const Eigen::VectorXd& ql) const override { return 0.0; }
  void Calc(const Eigen::VectorXd& ql, const Eigen::VectorXd& vl, ForceData* data) const override;
  void AddSecondOrder(const Eigen::VectorXd& ql, const Eigen::VectorXd& vl, const Eigen::VectorXd& y,
                      Eigen::MatrixXd* hqq, Eigen::MatrixXd* hqv, Eigen::MatrixXd* hvv) const override;
  // Numbers: [s_i.x, s_i.y, s_j.x, s_j.y, damping].
  int num_numbers() const override { return 5; }
  void CalcNumberTangent(const Eigen::VectorXd& ql, const Eigen::VectorXd& vl,
                         const Eigen::VectorXd& dnumbers, Eigen::VectorXd* dforce) const override;

 private:
  BodyPoint point_i_, point_j_;
  double damping_;
  std::vector<int> bodies_;
};

}  // namespace dae
