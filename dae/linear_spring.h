// Point-to-point linear spring between point s_i of body i and point s_j of body j (either may be
// kGround, its point is then a ground point). With d = p_i - p_j, p = r + A(theta) s:
//
//   rest_length L0 = 0:  V = k/2 |d|^2,           force on p_i  F = -k d  (smooth everywhere);
//   rest_length L0 > 0:  V = k/2 (|d| - L0)^2,    F = -k (|d| - L0) d / |d|.
//
// Body j receives -F at p_j. The generalized force is Q = -J_d^T dV/dd with J_d = dd/dq_local
// (the theta columns carry A'(theta) s, i.e. the torque of F about the centre of mass). For
// L0 > 0 the direction d/|d| and hence the force are undefined at |d| = 0: this singularity is
// not guarded (the force is set to zero there, its derivatives are then meaningless); use L0 = 0
// for springs whose ends may meet.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "dae/body_point.h"
#include "dae/force_element.h"

namespace dae {

class LinearSpring : public ForceElement {
 public:
  LinearSpring(std::string name, int body_i, const Eigen::Vector2d& s_i, int body_j,
               const Eigen::Vector2d& s_j, double stiffness, double rest_length = 0.0);

  std::vector<int> bodies() const override { return bodies_; }
  double PotentialEnergy(const Eigen::VectorXd& ql) const override;
  void Calc(const Eigen::VectorXd& ql, const Eigen::VectorXd& vl, ForceData* data) const override;
  void AddSecondOrder(const Eigen::VectorXd& ql, const Eigen::VectorXd& vl, const Eigen::VectorXd& y,
                      Eigen::MatrixXd* hqq, Eigen::MatrixXd* hqv, Eigen::MatrixXd* hvv) const override;
  // Numbers: [s_i.x, s_i.y, s_j.x, s_j.y, stiffness, rest_length].
  int num_numbers() const override { return 6; }
  void CalcNumberTangent(const Eigen::VectorXd& ql, const Eigen::VectorXd& vl,
                         const Eigen::VectorXd& dnumbers, Eigen::VectorXd* dforce) const override;

 private:
  BodyPoint point_i_, point_j_;
  double stiffness_, rest_length_;
  std::vector<int> bodies_;
};

}  // namespace dae
