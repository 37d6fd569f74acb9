// A point fixed on a body (or on the ground), as seen from an element's local coordinates.
// Shared by every two-point element (joints, springs, dampers) so that the point kinematics
//   p = r + A(theta) s,   dp/dq = [I2, A'(theta) s],   d2p/dtheta2 = -A(theta) s
// are written once. A ground point is fixed: p = s, no local coordinates.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "dae/body.h"

namespace dae {

struct BodyPoint {
  int body = kGround;
  Eigen::Vector2d s = Eigen::Vector2d::Zero();  // body-fixed (or ground) coordinates
  int local = -1;  // offset of the body's [x, y, theta] in the element's local vector; -1: ground

  bool grounded() const { return local < 0; }
  double Theta(const Eigen::VectorXd& ql) const { return grounded() ? 0.0 : ql[local + 2]; }
  // A(theta) s: the arm from the centre of mass to the point, in world axes.
  Eigen::Vector2d Arm(const Eigen::VectorXd& ql) const {
    return grounded() ? Eigen::Vector2d::Zero() : Eigen::Vector2d(Rotation(ql[local + 2]) * s);
  }
  // A'(theta) s = d(arm)/dtheta.
  Eigen::Vector2d ArmDerivative(const Eigen::VectorXd& ql) const {
    return grounded() ? Eigen::Vector2d::Zero()
                      : Eigen::Vector2d(RotationDerivative(ql[local + 2]) * s);
  }
  Eigen::Vector2d Position(const Eigen::VectorXd& ql) const {
    return grounded() ? s : Eigen::Vector2d(ql.segment<2>(local) + Rotation(ql[local + 2]) * s);
  }
  // Velocity of the point: rdot + A'(theta) s thetadot.
  Eigen::Vector2d Velocity(const Eigen::VectorXd& ql, const Eigen::VectorXd& vl) const {
    return grounded() ? Eigen::Vector2d::Zero()
                      : Eigen::Vector2d(vl.segment<2>(local) + ArmDerivative(ql) * vl[local + 2]);
  }
};

// Local layout of an element between body_i and body_j (either may be kGround): the bodies()
// list and the local offsets of both points.
inline std::vector<int> LayOutTwoPoints(BodyPoint* pi, BodyPoint* pj) {
  std::vector<int> bodies;
  pi->local = -1;
  pj->local = -1;
  if (pi->body != kGround) {
    pi->local = 3 * static_cast<int>(bodies.size());
    bodies.push_back(pi->body);
  }
  if (pj->body != kGround) {
    pj->local = 3 * static_cast<int>(bodies.size());
    bodies.push_back(pj->body);
  }
  return bodies;
}

}  // namespace dae
