#include "testing/catalogue_models.h"

#include <cmath>
#include <memory>
#include <string>

#include "common/input_error.h"
#include "dae/linear_constraint.h"
#include "dae/linear_spring.h"
#include "dae/revolute_joint.h"
#include "dae/translational_joint.h"

namespace dae {

namespace {

Eigen::Vector2d Direction(double theta) { return {std::cos(theta), std::sin(theta)}; }

Body Rod(const std::string& name, double m, double l, const Eigen::Vector2d& centre,
         double theta, const Eigen::Vector2d& centre_velocity, double omega) {
  Body b;
  b.name = name;
  b.mass = m;
  b.inertia = m * l * l / 3.0;
  b.q0 << centre, theta;
  b.v0 << centre_velocity, omega;
  return b;
}

Input Torque(const std::string& name, int body) {
  Input in;
  in.name = name;
  in.kind = InputKind::kTorque;
  in.body = body;
  return in;
}

}  // namespace

DescriptorModel MakePendulum(double m, double l, double theta0, double omega0) {
  DescriptorModel model;
  const Eigen::Vector2d e = Direction(theta0);
  const Eigen::Vector2d e_perp(-e.y(), e.x());
  const int rod = model.AddBody(Rod("rod", m, l, l * e, theta0, l * omega0 * e_perp, omega0));
  model.AddConstraint(std::make_unique<RevoluteJoint>("pin", rod, Eigen::Vector2d(-l, 0.0),
                                                      kGround, Eigen::Vector2d::Zero()));
  model.AddInput(Torque("u", rod));
  model.Finalize();
  return model;
}

DescriptorModel MakeTwoLinkArm(double m1, double l1, double m2, double l2, double th1,
                               double th2) {
  DescriptorModel model;
  const Eigen::Vector2d e1 = Direction(th1), e2 = Direction(th2);
  const Eigen::Vector2d zero = Eigen::Vector2d::Zero();
  const int link1 = model.AddBody(Rod("link1", m1, l1, l1 * e1, th1, zero, 0.0));
  const int link2 = model.AddBody(Rod("link2", m2, l2, 2.0 * l1 * e1 + l2 * e2, th2, zero, 0.0));
  model.AddConstraint(std::make_unique<RevoluteJoint>("shoulder", link1,
                                                      Eigen::Vector2d(-l1, 0.0), kGround, zero));
  model.AddConstraint(std::make_unique<RevoluteJoint>(
      "elbow", link1, Eigen::Vector2d(l1, 0.0), link2, Eigen::Vector2d(-l2, 0.0)));
  model.AddInput(Torque("u1", link1));
  model.AddInput(Torque("u2", link2));
  model.Finalize();
  return model;
}

DescriptorModel MakeSlidingMasses(double m1, double k1, double m2, double k2, double x0,
                                  double v0) {
  DescriptorModel model;
  const Eigen::Vector2d zero = Eigen::Vector2d::Zero();
  const Eigen::Vector2d x_axis(1.0, 0.0);
  int mass[2];
  const double masses[2] = {m1, m2}, stiffness[2] = {k1, k2};
  for (int i = 0; i < 2; ++i) {
    Body b;
    b.name = "mass" + std::to_string(i + 1);
    b.mass = masses[i];
    b.inertia = masses[i] / 6.0;
    b.q0 << x0, 0.0, 0.0;
    b.v0 << v0, 0.0, 0.0;
    mass[i] = model.AddBody(b);
  }
  for (int i = 0; i < 2; ++i) {
    const std::string k = std::to_string(i + 1);
    model.AddConstraint(
        std::make_unique<TranslationalJoint>("guide" + k, kGround, zero, x_axis, mass[i], zero));
    model.AddForceElement(
        std::make_unique<LinearSpring>("spring" + k, mass[i], zero, kGround, zero, stiffness[i]));
  }
  model.AddConstraint(std::make_unique<LinearConstraint>(
      "tie", std::vector<LinearTerm>{{mass[0], 0, 1.0}, {mass[1], 0, -1.0}}, 0.0));
  Input u;
  u.name = "u";
  u.kind = InputKind::kForceX;
  u.body = mass[0];
  model.AddInput(u);
  model.Finalize();
  return model;
}

DescriptorModel MakeChain(int n) {
  if (n < 1) throw common::InputError("MakeChain", "needs at least one link, got " + std::to_string(n));
  constexpr double kMass = 1.0, kHalfLength = 0.25;
  const double theta = -M_PI / 2.0 + 0.3;
  const Eigen::Vector2d e = Direction(theta);
  const Eigen::Vector2d zero = Eigen::Vector2d::Zero();
  DescriptorModel model;
  for (int k = 1; k <= n; ++k) {
    const std::string id = std::to_string(k);
    const int link = model.AddBody(Rod("link" + id, kMass, kHalfLength,
                                       (2 * k - 1) * kHalfLength * e, theta, zero, 0.0));
    if (k == 1) {
      model.AddConstraint(std::make_unique<RevoluteJoint>(
          "joint1", link, Eigen::Vector2d(-kHalfLength, 0.0), kGround, zero));
    } else {
      model.AddConstraint(std::make_unique<RevoluteJoint>(
          "joint" + id, link - 1, Eigen::Vector2d(kHalfLength, 0.0), link,
          Eigen::Vector2d(-kHalfLength, 0.0)));
    }
    model.AddInput(Torque("u" + id, link));
  }
  model.Finalize();
  return model;
}

}  // namespace dae
