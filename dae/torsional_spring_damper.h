// Torsional spring-damper on the relative rotation of body i and body j (either may be kGround,
// whose angle is 0):
//
//     phi = theta_i - theta_j - rest_angle,
//     torque on body i  tau = -k phi - c (omega_i - omega_j),
//
// body j receives -tau. V = k/2 phi^2 (the damping part dissipates c (omega_i - omega_j)^2).
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "dae/force_element.h"

namespace dae {

class TorsionalSpringDamper : public ForceElement {
 public:
  TorsionalSpringDamper(std::string name, int body_i, int body_j, double stiffness,
                        double rest_angle = 0.0, double damping = 0.0);

  std::vector<int> bodies() const override { return bodies_; }
  double PotentialEnergy(const Eigen::VectorXd& ql) const override;
  void Calc(const Eigen::VectorXd& ql, const Eigen::VectorXd& vl, ForceData* data) const override;
  // Linear in (q, v): no second derivatives.
  void AddSecondOrder(const Eigen::VectorXd&, const Eigen::VectorXd&, const Eigen::VectorXd&,
                      Eigen::MatrixXd*, Eigen::MatrixXd*, Eigen::MatrixXd*) const override {}
  // Numbers: [stiffness, rest_angle, damping].
  int num_numbers() const override { return 3; }
  void CalcNumberTangent(const Eigen::VectorXd& ql, const Eigen::VectorXd& vl,
                         const Eigen::VectorXd& dnumbers, Eigen::VectorXd* dforce) const override;

 private:
  double RelativeAngle(const Eigen::VectorXd& x) const;  // theta_i - theta_j (or rates)
  Eigen::VectorXd sign_;  // +1 on theta_i, -1 on theta_j, 0 elsewhere (local)
  double stiffness_, rest_angle_, damping_;
  std::vector<int> bodies_;
};

}  // namespace dae
