// A driven planar mechanism as a function of the design b: bodies (mass, inertia about the centre
// of mass), revolute joints between body points, driving constraints and named body points, with
// every number allowed to depend on b. Coordinates as in dae/: q_i = [x_i, y_i, theta_i] of each
// body's centre of mass, M = diag(m_i, m_i, I_i).
//
// A MechanismDefinition is built once from a generic builder (a callable templated on the
// scalar): evaluated with doubles it gives the data of one design, with design::Dual seeded in
// one design variable it gives the exact derivative of every datum with respect to that variable
// (how the data depend on b is whatever the builder computes: joint points, lengths, composite
// masses with counterweights...). The topology (counts, body indices, names) must not depend on b.
//
// Driving constraint k prescribes theta_i - theta_j = offset_k(b) + rate_k * alpha (body j may be
// the ground, theta = 0): a crank angle as a function of the input alpha. With the drivers the
// mechanism has as many scalar constraints as coordinates.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "dae/body.h"
#include "design/dual.h"

namespace design {

constexpr int kGround = dae::kGround;

template <class T>
struct BodyData {
  std::string name;
  T mass = T(0.0);
  T inertia = T(0.0);
  Eigen::Vector3d guess = Eigen::Vector3d::Zero();  // [x, y, theta] to start the first assembly
};

// Phi = (r_i + A(theta_i) s_i) - (r_j + A(theta_j) s_j); s relative to the centre of mass, a
// ground point when the body is kGround. Multipliers (fx, fy): the force of body j on body i.
template <class T>
struct JointData {
  std::string name;
  int body_i = kGround;
  Vec2<T> s_i = Vec2<T>::Zero();
  int body_j = kGround;
  Vec2<T> s_j = Vec2<T>::Zero();
};

// Phi = theta_i - theta_j - offset - rate * alpha. Multiplier: the torque of body j on body i
// (the input torque when j is the ground).
template <class T>
struct DriverData {
  std::string name;
  int body_i = kGround;
  int body_j = kGround;
  T offset = T(0.0);
  double rate = 1.0;
};

// A point fixed on a body (kGround: a fixed point), for functionals.
template <class T>
struct PointData {
  std::string name;
  int body = kGround;
  Vec2<T> s = Vec2<T>::Zero();
};

template <class T>
struct MechanismData {
  std::vector<BodyData<T>> bodies;
  std::vector<JointData<T>> joints;
  std::vector<DriverData<T>> drivers;
  std::vector<PointData<T>> points;
  Vec2<T> gravity = Vec2<T>::Zero();

  int nq() const { return 3 * static_cast<int>(bodies.size()); }
  int nlambda() const { return 2 * static_cast<int>(joints.size()) + static_cast<int>(drivers.size()); }
  int FindPoint(const std::string& name) const {
    for (size_t k = 0; k < points.size(); ++k)
      if (points[k].name == name) return static_cast<int>(k);
    return -1;
  }
  int FindJoint(const std::string& name) const {
    for (size_t k = 0; k < joints.size(); ++k)
      if (joints[k].name == name) return static_cast<int>(k);
    return -1;
  }
};

// The same data with every number promoted to a Dual of zero derivative.
MechanismData<Dual> Promote(const MechanismData<double>& data);

class MechanismDefinition {
 public:
  using DoubleBuilder = std::function<MechanismData<double>(const Eigen::VectorXd&)>;
  using DualBuilder = std::function<MechanismData<Dual>(const Vector<Dual>&)>;

  MechanismDefinition() = default;
  // build: a generic callable, build(const Vector<T>& b) -> MechanismData<T> for T = double and
  // Dual (a C++14 generic lambda). num_design: the length of b.
  template <class Builder>
  MechanismDefinition(int num_design, Builder build)
      : num_design_(num_design),
        build_double_([build](const Eigen::VectorXd& b) { return build(b); }),
        build_dual_([build](const Vector<Dual>& b) { return build(b); }) {}

  int num_design() const { return num_design_; }
  // Throws common::InputError when the data are inconsistent (body indices, sizes, a mechanism
  // whose drivers leave degrees of freedom or over-constrain, non-positive masses).
  MechanismData<double> Build(const Eigen::VectorXd& b) const;
  MechanismData<Dual> Build(const Vector<Dual>& b) const { return build_dual_(b); }

 private:
  int num_design_ = 0;
  DoubleBuilder build_double_;
  DualBuilder build_dual_;
};

// Checks counts and indices: one line naming the culprit (common::InputError).
void CheckMechanism(const MechanismData<double>& data);

}  // namespace design
