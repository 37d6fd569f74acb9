// The chain CH-N (PROBLEMS.md) at the problem files' tolerances (GGL, rtol 1e-9, atol 1e-11),
// released from rest, crossing the nodes of a 100-interval control grid, against the
// minimal-coordinate model (problems::MinimalChain, CVODE):
// CH-64 used to fail with IDA_CONV_FAIL (dmoc simulate: t = 0.26; with 100 restarts: t = 0.04):
// GGL's mu converged against 1 / atol_mu, beyond the round-off of the Newton update after the
// small steps of a restart (IntegratorOptions::mu_weights_from_positions).
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "dae/catalogue_models.h"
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

}  // namespace
}  // namespace dae
