// The 3-stage Radau IIA collocation rule (order 5, stiffly accurate: the last stage is the end
// of the interval, so an algebraic equation imposed at the stages holds at every mesh node).
// On an interval [t, t + h] the state is the cubic through its value at tau_0 = 0 and at the
// stages tau_j = c_j (j = 1..3); its derivative at stage j is (1/h) sum_k D(j-1, k) x_k.
#pragma once

#include <Eigen/Core>

namespace ocp {
namespace collocation {

struct RadauIIA {
  static constexpr int kStages = 3;
  Eigen::Vector3d c;                 // (4 - sqrt 6)/10, (4 + sqrt 6)/10, 1
  Eigen::Vector3d b;                 // quadrature weights (16 - sqrt 6)/36, (16 + sqrt 6)/36, 1/9
  Eigen::Matrix<double, 3, 4> D;     // d/dtau of the Lagrange basis on (0, c1, c2, c3) at c_j
  Eigen::Vector4d tau;               // (0, c1, c2, c3)
  RadauIIA();
  // Values of the Lagrange basis on tau at s in [0, 1] (the collocation polynomial).
  Eigen::Vector4d Basis(double s) const;
  // Their derivatives d/ds at s.
  Eigen::Vector4d BasisDerivative(double s) const;
};

const RadauIIA& Radau();

}  // namespace collocation
}  // namespace ocp
