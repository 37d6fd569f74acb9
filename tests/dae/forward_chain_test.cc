// The chain CH-N (docs/catalogue.md §5) at the problem files' tolerances (GGL, rtol 1e-9,
// atol 1e-11), released from rest, crossing the nodes of a 100-interval control grid, against
// the minimal-coordinate model (problems::MinimalChain, CVODE). CH-64 fails with IDA_CONV_FAIL
// when GGL's mu converges against 1 / atol_mu, beyond the round-off of the Newton update after
// the small steps of a restart (IntegratorOptions::mu_weights_from_positions; a test below
// keeps that failure).
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "testing/catalogue_models.h"
#include "dae/forward_integrator.h"
#include "problems/minimal/minimal_chain.h"
#include "tests/dae/forward_test_util.h"

namespace dae {
namespace {

// u = 0 as a piecewise-linear control on 100 intervals (nodes every 0.01, continuous).
class ZeroOnNodes : public ControlFunction {
 public:
  explicit ZeroOnNodes(int nu) : nu_(nu) {}
  int nu() const override { return nu_; }
  std::vector<double> Breakpoints() const override {
    std::vector<double> b;
    for (int k = 1; k < 100; ++k) b.push_back(0.01 * k);
    return b;
  }
  bool IsContinuousAt(int) const override { return true; }
  void Eval(double, int, Eigen::VectorXd* u, Eigen::VectorXd* u_dot) const override {
    u->setZero(nu_);
    if (u_dot) u_dot->setZero(nu_);
  }

 private:
  int nu_;
};

IntegrationResult RunChain(int n, IntegratorOptions options, Trajectory* tr,
                           bool restart = false) {
  const DescriptorModel model = MakeChain(n);
  ZeroOnNodes zero(n);
  options.restart_at_continuous_breakpoints = restart;
  ForwardIntegrator integrator(model, options);
  const ConsistentState x0 = integrator.MakeConsistent(0.0, model.InitialPositions(),
                                                       model.InitialVelocities(), zero);
  return integrator.Solve(x0, 1.0, zero, testing::Grid(0, 1, 20), nullptr, tr);
}

class ChainTest : public ::testing::TestWithParam<int> {};

TEST_P(ChainTest, FreeFallMatchesMinimalModel) {
  const int n = GetParam();
  Trajectory tr;
  const IntegrationResult r = RunChain(n, IntegratorOptions(), &tr);
  ASSERT_EQ(r.status, IntegrationStatus::kSuccess) << r.message;
  const problems::MinimalChain mm(n);
  Eigen::VectorXd x0 = Eigen::VectorXd::Zero(2 * n);
  x0.head(n).setConstant(-M_PI / 2 + 0.3);
  const auto zero = [n](double) { return Eigen::VectorXd::Zero(n).eval(); };
  const problems::MinimalSolution ref =
      problems::SimulateMinimal(mm, zero, x0, testing::Grid(0, 1, 20), 1e-11, 1e-13);
  ASSERT_TRUE(ref.ok);
  std::vector<Eigen::VectorXd> u_ref(tr.t.size(), Eigen::VectorXd::Zero(n));
  const testing::Comparison c = testing::Compare(mm, tr, ref.x, u_ref);
  // The acceptance tolerances of the pendulum and arm tests (measured, N = 2..64: theta <= 3.3e-9,
  // lambda <= 1.2e-7 relative).
  EXPECT_LT(c.max_theta_error, 1e-7) << n << " links";
  EXPECT_LT(c.relative_lambda_error(), 1e-6) << n << " links";
  EXPECT_LT(c.max_phi, 1e-10);
  EXPECT_LT(c.max_phi_dot, 1e-8);
}

INSTANTIATE_TEST_SUITE_P(Links, ChainTest, ::testing::Values(2, 8, 32, 64));

TEST(ChainTest, SixtyFourLinksWithRestartsAtEveryNode) {
  Trajectory tr;
  const IntegrationResult r = RunChain(64, IntegratorOptions(), &tr, /*restart=*/true);
  EXPECT_EQ(r.status, IntegrationStatus::kSuccess) << r.message;
}

TEST(ChainTest, PerComponentMuWeightsFailOnSixtyFourLinks) {
  IntegratorOptions o;
  o.mu_weights_from_positions = false;
  Trajectory tr;
  // With a restart at every node (the small steps after each restart), as dmoc simulate ran it.
  const IntegrationResult r = RunChain(64, o, &tr, /*restart=*/true);
  EXPECT_EQ(r.status, IntegrationStatus::kFailure);
  EXPECT_NE(r.message.find("IDA_CONV_FAIL"), std::string::npos) << r.message;
}

// A smooth torque on every link, no breakpoints.
class SineTorques : public ControlFunction {
 public:
  explicit SineTorques(int nu) : nu_(nu) {}
  int nu() const override { return nu_; }
  void Eval(double t, int, Eigen::VectorXd* u, Eigen::VectorXd* u_dot) const override {
    u->resize(nu_);
    if (u_dot) u_dot->resize(nu_);
    for (int k = 0; k < nu_; ++k) {
      (*u)[k] = 0.5 * std::sin(2 * M_PI * t + k);
      if (u_dot) (*u_dot)[k] = M_PI * std::cos(2 * M_PI * t + k);
    }
  }

 private:
  int nu_;
};

// Newton's law for the links k..N below joint k (torques are couples, they add no force):
// joint1 (ground on link1) = N (a_c - g), joint k >= 2 (link k on link k-1) = M_k (g - a_c),
// M_k = N - k + 1, a_c the sub-chain's centre of mass. Integrated over [0, T]:
//     int lambda_k dt = +-M_k (v_c(T) - v_c(0) -+ g T).
// So 1/2 w int |lambda_k|^2 = 1/2 w M_k^2 (g^2 T - 2 g . (v_c(T) - v_c(0)) + int |a_c|^2): the
// chains' reaction-force cost holds a term w g M_k^2 v_c,y(T) of the end state alone, whose
// weight w g sum_k M_k^2 grows as N^3 (docs/benchmarks.md §6: why CH-32 and CH-64 do not
// converge). The multipliers of the descriptor integration satisfy it to the integration error.
TEST(ChainTest, ReactionImpulsesAreTheMomentumChangesOfTheLinksBelow) {
  const int n = 8;
  const DescriptorModel model = MakeChain(n);
  const SineTorques torques(n);
  IntegratorOptions options;
  options.rtol = 1e-10;
  options.atol = 1e-12;
  ForwardIntegrator integrator(model, options);
  const ConsistentState x0 = integrator.MakeConsistent(0.0, model.InitialPositions(),
                                                       model.InitialVelocities(), torques);
  Trajectory tr;
  const int steps = 2000;  // Simpson's rule on the output grid: error ~1e-13 here
  const IntegrationResult r =
      integrator.Solve(x0, 1.0, torques, testing::Grid(0, 1, steps), nullptr, &tr);
  ASSERT_EQ(r.status, IntegrationStatus::kSuccess) << r.message;
  const double h = 1.0 / steps, g = 9.81;
  const Eigen::Vector2d gravity(0.0, -g);
  for (int k = 1; k <= n; ++k) {
    Eigen::Vector2d impulse = Eigen::Vector2d::Zero();
    for (int i = 0; i <= steps; ++i) {
      const double simpson = (i == 0 || i == steps) ? 1 : (i % 2 ? 4 : 2);
      impulse += simpson * h / 3 * tr.lambda.block<2, 1>(2 * (k - 1), i);
    }
    Eigen::Vector2d dv = Eigen::Vector2d::Zero();  // momentum change of links k..N (m = 1)
    for (int b = k - 1; b < n; ++b) {
      dv += tr.v.block<2, 1>(3 * b, steps) - tr.v.block<2, 1>(3 * b, 0);
    }
    const double mass = n - k + 1;
    const Eigen::Vector2d expected =
        (k == 1 ? 1.0 : -1.0) * (dv - mass * gravity * 1.0);
    // Measured 2.6e-10 M_k g (joint1) .. 3.9e-11 M_k g (joint8).
    EXPECT_LT((impulse - expected).norm(), 1e-8 * mass * g) << "joint" << k;
    // The motion is not trivial: the links below gained momentum.
    if (k == 1) EXPECT_GT(dv.norm(), 0.1);
  }
}

}  // namespace
}  // namespace dae
