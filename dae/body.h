// A planar rigid body in Cartesian (descriptor) coordinates q_i = [x_i, y_i, theta_i]:
// position of the centre of mass and orientation. Its mass matrix is diag(m, m, I), constant.
#pragma once

#include <string>

#include <Eigen/Core>

namespace dae {

// Index used for "the ground" wherever a body index is expected.
constexpr int kGround = -1;

struct Body {
  std::string name;
  double mass = 0.0;     // > 0
  double inertia = 0.0;  // about the centre of mass, > 0
  Eigen::Vector3d q0 = Eigen::Vector3d::Zero();  // initial [x, y, theta]
  Eigen::Vector3d v0 = Eigen::Vector3d::Zero();  // initial [x', y', theta']
};

// Rotation matrix A(theta) of Sohoni-Haug eq. 2.1 and its derivative dA/dtheta.
inline Eigen::Matrix2d Rotation(double theta) {
  const double c = std::cos(theta), s = std::sin(theta);
  Eigen::Matrix2d a;
  a << c, -s, s, c;
  return a;
}
inline Eigen::Matrix2d RotationDerivative(double theta) {
  const double c = std::cos(theta), s = std::sin(theta);
  Eigen::Matrix2d a;
  a << -s, -c, c, -s;
  return a;
}

}  // namespace dae
