// Minimal-coordinate models: energy conservation, and the descriptor quantities they return
// checked against the descriptor equations M q'' - Phi_q^T lambda = f written out here
// independently (joints as Phi = point on body i - point on body j, docs/catalogue.md §1).
#include <cmath>
#include <memory>
#include <vector>

#include <gtest/gtest.h>

#include "problems/minimal/minimal_chain.h"
#include "problems/minimal/minimal_pendulum.h"
#include "problems/minimal/minimal_sliding_masses.h"
#include "problems/minimal/minimal_two_link_arm.h"

namespace problems {
namespace {

constexpr double kEnergyTol = 1e-10;     // relative to the energy scale, CVODE at 1e-12/1e-14
constexpr double kNewtonEulerTol = 1e-7; // relative; q'' by central differences, h = 1e-4
constexpr double kExactTol = 1e-12;      // closed-form identities

// Descriptor data of a model with revolute joints (or, for SM, guides and the tie).
struct Revolute {
  int i, j;                // body indices, -1 = ground
  Eigen::Vector2d si, sj;  // body-fixed attachment points (ground: the point itself)
};
struct Descriptor {
  std::vector<double> mass, inertia;
  std::vector<Revolute> joints;
  std::vector<int> torque_body;  // input k is a torque on this body
};

Eigen::Matrix2d RotationDerivative(double th) {
  Eigen::Matrix2d a;
  a << -std::sin(th), -std::cos(th), std::cos(th), -std::sin(th);
  return a;
}
Eigen::Matrix2d Rotation(double th) {
  Eigen::Matrix2d a;
  a << std::cos(th), -std::sin(th), std::sin(th), std::cos(th);
  return a;
}

// Phi_q of all revolute joints (2 rows each) at q.
Eigen::MatrixXd RevoluteJacobian(const Descriptor& d, const Eigen::VectorXd& q) {
  Eigen::MatrixXd jac = Eigen::MatrixXd::Zero(2 * d.joints.size(), q.size());
  for (size_t k = 0; k < d.joints.size(); ++k) {
    const Revolute& r = d.joints[k];
    if (r.i >= 0) {
      jac.block(2 * k, 3 * r.i, 2, 2).setIdentity();
      jac.block(2 * k, 3 * r.i + 2, 2, 1) = RotationDerivative(q(3 * r.i + 2)) * r.si;
    }
    if (r.j >= 0) {
      jac.block(2 * k, 3 * r.j, 2, 2) = -Eigen::Matrix2d::Identity();
      jac.block(2 * k, 3 * r.j + 2, 2, 1) = -RotationDerivative(q(3 * r.j + 2)) * r.sj;
    }
  }
  return jac;
}

Eigen::VectorXd RevolutePhi(const Descriptor& d, const Eigen::VectorXd& q) {
  Eigen::VectorXd phi(2 * d.joints.size());
  for (size_t k = 0; k < d.joints.size(); ++k) {
    const Revolute& r = d.joints[k];
    Eigen::Vector2d p = Eigen::Vector2d::Zero();
    if (r.i >= 0) p += q.segment<2>(3 * r.i) + Rotation(q(3 * r.i + 2)) * r.si;
    else p += r.si;
    if (r.j >= 0) p -= q.segment<2>(3 * r.j) + Rotation(q(3 * r.j + 2)) * r.sj;
    else p -= r.sj;
    phi.segment<2>(2 * k) = p;
  }
  return phi;
}

Eigen::VectorXd DescriptorAcceleration(const MinimalModel& m, const Eigen::VectorXd& x,
                                       const Eigen::VectorXd& u) {
  Eigen::VectorXd dx;
  m.Rhs(0.0, x, u, &dx);
  const double h = 1e-4;
  return (m.DescriptorVelocities(x + h * dx) - m.DescriptorVelocities(x - h * dx)) / (2.0 * h);
}

// M q'' - Phi_q^T lambda - f, gravity (0, -g) on every body, torques on the listed bodies.
Eigen::VectorXd NewtonEulerResidual(const MinimalModel& m, const Descriptor& d,
                                    const Eigen::VectorXd& x, const Eigen::VectorXd& u) {
  const Eigen::VectorXd q = m.DescriptorPositions(x);
  const Eigen::VectorXd a = DescriptorAcceleration(m, x, u);
  const Eigen::VectorXd lambda = m.ReactionForces(0.0, x, u);
  Eigen::VectorXd res = -RevoluteJacobian(d, q).transpose() * lambda;
  for (size_t b = 0; b < d.mass.size(); ++b) {
    res(3 * b) += d.mass[b] * a(3 * b);
    res(3 * b + 1) += d.mass[b] * a(3 * b + 1) + d.mass[b] * kGravity;
    res(3 * b + 2) += d.inertia[b] * a(3 * b + 2);
  }
  for (size_t k = 0; k < d.torque_body.size(); ++k) res(3 * d.torque_body[k] + 2) -= u(k);
  return res;
}

Descriptor ChainDescriptor(const std::vector<double>& m, const std::vector<double>& l) {
  Descriptor d;
  for (size_t i = 0; i < m.size(); ++i) {
    d.mass.push_back(m[i]);
    d.inertia.push_back(m[i] * l[i] * l[i] / 3.0);
    d.torque_body.push_back(static_cast<int>(i));
    if (i == 0) d.joints.push_back({0, -1, Eigen::Vector2d(-l[0], 0.0), Eigen::Vector2d::Zero()});
    else
      d.joints.push_back({static_cast<int>(i) - 1, static_cast<int>(i),
                          Eigen::Vector2d(l[i - 1], 0.0), Eigen::Vector2d(-l[i], 0.0)});
  }
  return d;
}

// Checks constraints, velocity consistency and Newton-Euler at a few generic states.
void CheckDescriptorConsistency(const MinimalModel& m, const Descriptor& d) {
  std::srand(7);
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::VectorXd x = 2.0 * Eigen::VectorXd::Random(m.nx());
    const Eigen::VectorXd u = 5.0 * Eigen::VectorXd::Random(m.nu());
    const Eigen::VectorXd q = m.DescriptorPositions(x);
    const Eigen::VectorXd v = m.DescriptorVelocities(x);
    EXPECT_LT(RevolutePhi(d, q).lpNorm<Eigen::Infinity>(), kExactTol);
    EXPECT_LT((RevoluteJacobian(d, q) * v).lpNorm<Eigen::Infinity>(), kExactTol);
    // v = dq/dt along the flow.
    Eigen::VectorXd dx;
    m.Rhs(0.0, x, u, &dx);
    const double h = 1e-5;
    const Eigen::VectorXd v_fd =
        (m.DescriptorPositions(x + h * dx) - m.DescriptorPositions(x - h * dx)) / (2.0 * h);
    EXPECT_LT((v_fd - v).lpNorm<Eigen::Infinity>(), 1e-8 * (1.0 + v.lpNorm<Eigen::Infinity>()));
    const double scale = 1.0 + m.ReactionForces(0.0, x, u).lpNorm<Eigen::Infinity>();
    const Eigen::VectorXd res = NewtonEulerResidual(m, d, x, u);
    EXPECT_LT(res.lpNorm<Eigen::Infinity>(), kNewtonEulerTol * scale) << res.transpose();
  }
}

void CheckEnergyConservation(const MinimalModel& m, const Eigen::VectorXd& x0, double tf) {
  std::vector<double> times;
  for (int k = 0; k <= 20; ++k) times.push_back(tf * k / 20.0);
  const MinimalSolution sol =
      SimulateMinimal(m, [&](double) { return Eigen::VectorXd::Zero(m.nu()); }, x0, times);
  ASSERT_TRUE(sol.ok);
  const double e0 = m.Energy(x0);
  double drift = 0.0;
  for (size_t k = 0; k < times.size(); ++k)
    drift = std::max(drift, std::abs(m.Energy(sol.x.col(k)) - e0));
  EXPECT_LT(drift, kEnergyTol * std::max(1.0, std::abs(e0))) << "energy " << e0;
}

TEST(MinimalPendulum, HangingAtRestCarriesItsWeight) {
  const MinimalPendulum p(10.0, 1.0);
  const Eigen::Vector2d x(-M_PI / 2.0, 0.0);
  const Eigen::VectorXd u = Eigen::VectorXd::Zero(1);
  Eigen::VectorXd dx;
  p.Rhs(0.0, x, u, &dx);
  EXPECT_NEAR(dx(1), 0.0, kExactTol);
  const Eigen::VectorXd lambda = p.ReactionForces(0.0, x, u);
  EXPECT_NEAR(lambda(0), 0.0, kExactTol);
  EXPECT_NEAR(lambda(1), 10.0 * kGravity, kExactTol);
  const Eigen::VectorXd q = p.DescriptorPositions(x);
  EXPECT_NEAR(q(0), 0.0, kExactTol);
  EXPECT_NEAR(q(1), -1.0, kExactTol);
}

TEST(MinimalPendulum, SuhEquation514) {
  const MinimalPendulum p(10.0, 1.0);
  const Eigen::Vector2d x(0.3, -0.7);
  Eigen::VectorXd dx;
  p.Rhs(0.0, x, Eigen::VectorXd::Constant(1, 2.5), &dx);
  EXPECT_NEAR(dx(0), -0.7, kExactTol);
  EXPECT_NEAR(dx(1), -(3.0 * kGravity / 4.0) * std::cos(0.3) + 3.0 * 2.5 / 40.0, kExactTol);
}

TEST(MinimalPendulum, NewtonEuler) {
  const MinimalPendulum p(10.0, 1.0);
  CheckDescriptorConsistency(p, ChainDescriptor({10.0}, {1.0}));
}

TEST(MinimalPendulum, EnergyConserved) {
  CheckEnergyConservation(MinimalPendulum(10.0, 1.0), Eigen::Vector2d(-0.5236, 1.0), 2.0);
}

TEST(MinimalTwoLinkArm, HangingAtRest) {
  const MinimalTwoLinkArm arm(1.0, 0.5, 2.0, 0.3);
  const Eigen::Vector4d x(-M_PI / 2.0, -M_PI / 2.0, 0.0, 0.0);
  const Eigen::VectorXd u = Eigen::VectorXd::Zero(2);
  Eigen::VectorXd dx;
  arm.Rhs(0.0, x, u, &dx);
  EXPECT_LT(dx.tail(2).lpNorm<Eigen::Infinity>(), kExactTol);
  const Eigen::VectorXd lambda = arm.ReactionForces(0.0, x, u);
  // Ground holds both links; link 2 pulls link 1 down with its weight.
  EXPECT_NEAR(lambda(0), 0.0, kExactTol);
  EXPECT_NEAR(lambda(1), 3.0 * kGravity, kExactTol);
  EXPECT_NEAR(lambda(2), 0.0, kExactTol);
  EXPECT_NEAR(lambda(3), -2.0 * kGravity, kExactTol);
}

TEST(MinimalTwoLinkArm, NewtonEuler) {
  const MinimalTwoLinkArm arm(1.0, 0.5, 2.0, 0.3);
  CheckDescriptorConsistency(arm, ChainDescriptor({1.0, 2.0}, {0.5, 0.3}));
}

TEST(MinimalTwoLinkArm, EnergyConserved) {
  CheckEnergyConservation(MinimalTwoLinkArm(), Eigen::Vector4d(-M_PI / 3, -M_PI / 6, 0, 0), 2.0);
}

// The arm's explicit 2x2 equations and the chain's general mass matrix are separate code.
TEST(MinimalTwoLinkArm, EqualsTwoLinkChain) {
  const MinimalTwoLinkArm arm(1.0, 0.25, 1.0, 0.25);
  const MinimalChain chain(2);
  const Eigen::Vector4d x(0.4, -1.1, 0.8, -2.0);
  const Eigen::Vector2d u(1.5, -0.5);
  Eigen::VectorXd da, dc;
  arm.Rhs(0.0, x, u, &da);
  chain.Rhs(0.0, x, u, &dc);
  EXPECT_LT((da - dc).lpNorm<Eigen::Infinity>(), kExactTol);
  EXPECT_LT((arm.ReactionForces(0, x, u) - chain.ReactionForces(0, x, u)).lpNorm<Eigen::Infinity>(),
            kExactTol);
  EXPECT_LT((arm.DescriptorVelocities(x) - chain.DescriptorVelocities(x)).lpNorm<Eigen::Infinity>(),
            kExactTol);
  EXPECT_NEAR(arm.Energy(x), chain.Energy(x), kExactTol);
}

TEST(MinimalChain, OneLinkIsThePendulum) {
  const MinimalChain chain(1);
  const MinimalPendulum p(1.0, 0.25);
  const Eigen::Vector2d x(0.4, 0.8);
  const Eigen::VectorXd u = Eigen::VectorXd::Constant(1, 0.3);
  Eigen::VectorXd dp, dc;
  p.Rhs(0.0, x, u, &dp);
  chain.Rhs(0.0, x, u, &dc);
  EXPECT_LT((dp - dc).lpNorm<Eigen::Infinity>(), kExactTol);
  EXPECT_LT((p.ReactionForces(0, x, u) - chain.ReactionForces(0, x, u)).lpNorm<Eigen::Infinity>(),
            kExactTol);
  EXPECT_NEAR(p.Energy(x), chain.Energy(x), kExactTol);
}

TEST(MinimalChain, NewtonEuler) {
  for (int n : {1, 3, 5}) {
    const MinimalChain chain(n);
    CheckDescriptorConsistency(chain, ChainDescriptor(std::vector<double>(n, 1.0),
                                                      std::vector<double>(n, 0.25)));
  }
}

TEST(MinimalChain, EnergyConserved) {
  const int n = 4;
  Eigen::VectorXd x0 = Eigen::VectorXd::Zero(2 * n);
  x0.head(n).setConstant(-M_PI / 2 + 0.3);
  x0(n) = 1.0;  // some motion
  CheckEnergyConservation(MinimalChain(n), x0, 1.0);
}

TEST(MinimalSlidingMasses, ClosedFormFreeMotion) {
  // SM-1a with u = 0: x = cos(w t) + (2 / w) sin(w t), w^2 = (k1 + k2) / (m1 + m2).
  const MinimalSlidingMasses sm(10.0, 20.0, 5.0, 10.0);
  const double w = std::sqrt(30.0 / 15.0);
  std::vector<double> times{0.0, 0.25, 0.5, 1.0};
  const MinimalSolution sol = SimulateMinimal(sm, [](double) { return Eigen::VectorXd::Zero(1); },
                                              Eigen::Vector2d(1.0, 2.0), times);
  ASSERT_TRUE(sol.ok);
  for (size_t k = 0; k < times.size(); ++k) {
    const double t = times[k];
    EXPECT_NEAR(sol.x(0, k), std::cos(w * t) + 2.0 / w * std::sin(w * t), 1e-10);
    EXPECT_NEAR(sol.x(1, k), -w * std::sin(w * t) + 2.0 * std::cos(w * t), 1e-10);
  }
}

TEST(MinimalSlidingMasses, MultipliersSatisfyBothMasses) {
  const double m1 = 0.5, k1 = 1.0, m2 = 0.5, k2 = 10.0;
  const MinimalSlidingMasses sm(m1, k1, m2, k2);
  const Eigen::Vector2d x(0.7, -1.3);
  const Eigen::VectorXd u = Eigen::VectorXd::Constant(1, 2.0);
  const Eigen::VectorXd lambda = sm.ReactionForces(0.0, x, u);
  const Eigen::VectorXd q = sm.DescriptorPositions(x);
  const Eigen::VectorXd a = DescriptorAcceleration(sm, x, u);
  // Phi = [y1, th1, y2, th2, x1 - x2]; M q'' - Phi_q^T lambda = f row by row.
  EXPECT_NEAR(q(0) - q(3), 0.0, kExactTol);
  const double tol = kNewtonEulerTol * (1.0 + lambda.lpNorm<Eigen::Infinity>());
  EXPECT_NEAR(m1 * a(0) - lambda(4), -k1 * q(0) + u(0), tol);
  EXPECT_NEAR(m2 * a(3) + lambda(4), -k2 * q(3), tol);
  EXPECT_NEAR(m1 * a(1) - lambda(0), -m1 * kGravity, tol);
  EXPECT_NEAR(m2 * a(4) - lambda(2), -m2 * kGravity, tol);
  EXPECT_NEAR(lambda(1), 0.0, kExactTol);
  EXPECT_NEAR(lambda(3), 0.0, kExactTol);
}

TEST(MinimalSlidingMasses, EqualFrequenciesNeedNoTie) {
  // SM-1b: k1 / m1 = k2 / m2, so with u = 0 the masses would move together anyway.
  const MinimalSlidingMasses sm(10.0, 20.0, 5.0, 10.0);
  const Eigen::Vector2d x(0.9, 1.7);
  EXPECT_NEAR(sm.ReactionForces(0.0, x, Eigen::VectorXd::Zero(1))(4), 0.0, kExactTol);
}

TEST(MinimalSlidingMasses, EnergyConserved) {
  CheckEnergyConservation(MinimalSlidingMasses(0.5, 1.0, 0.5, 10.0), Eigen::Vector2d(1.0, 0.0),
                          2.0);
}

}  // namespace
}  // namespace problems
