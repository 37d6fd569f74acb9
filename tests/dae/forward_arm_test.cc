// Forward integration of the two-link arm MP-3a (docs/catalogue.md §4: th1 = -pi/3, th2 = -pi/6, at
// rest) against the minimal-coordinate model (problems::MinimalTwoLinkArm, CVODE at rtol 1e-12),
// for the default formulation (GGL, rtol 1e-10) and for index 3 (rtol 1e-12; it does not reach the
// multiplier tolerance, see the pendulum test).
#include <cmath>

#include <gtest/gtest.h>

#include "testing/catalogue_models.h"
#include "dae/forward_integrator.h"
#include "problems/minimal/minimal_two_link_arm.h"
#include "tests/dae/forward_test_util.h"

namespace dae {
namespace {

using testing::Grid;
using testing::Options;

constexpr double kM1 = 1.0, kL1 = 0.5, kM2 = 1.0, kL2 = 0.5, kTf = 1.0;
const double kTh1 = -M_PI / 3.0, kTh2 = -M_PI / 6.0;
constexpr double kThetaTol = 1e-7;
constexpr double kLambdaRelTol = 1e-6;
constexpr double kIndex3LambdaRelTol = 1e-4;  // measured <= 2.8e-6 at rtol 1e-12
constexpr double kPhiTol = 1e-10;
constexpr double kPhiDotTol = 1e-8;

Eigen::VectorXd X0() { return Eigen::Vector4d(kTh1, kTh2, 0.0, 0.0); }
Eigen::VectorXd Zero(double) { return Eigen::VectorXd::Zero(2); }
// A smooth torque pair that drives the arm well away from the free swing.
Eigen::VectorXd Torque(double t) {
  return Eigen::Vector2d(2.0 * std::sin(2.0 * t) + 1.0, std::cos(3.0 * t));
}
Eigen::VectorXd TorqueDot(double t) {
  return Eigen::Vector2d(4.0 * std::cos(2.0 * t), -3.0 * std::sin(3.0 * t));
}

struct Case {
  const char* name;
  Formulation formulation;
  double rtol, atol, lambda_tol;
};

class ArmTest : public ::testing::TestWithParam<Case> {};

TEST_P(ArmTest, FreeSwingMatchesMinimalModel) {
  const Case& c = GetParam();
  const DescriptorModel model = MakeTwoLinkArm(kM1, kL1, kM2, kL2, kTh1, kTh2);
  const problems::MinimalTwoLinkArm mm(kM1, kL1, kM2, kL2);
  const auto cmp = testing::RunSmooth(model, mm, X0(), Zero, Zero,
                                      Options(c.formulation, c.rtol, c.atol), Grid(0, kTf, 100));
  ExpectMatchesMinimalModel(cmp, c.lambda_tol);
}

TEST_P(ArmTest, DrivenArmMatchesMinimalModel) {
  const Case& c = GetParam();
  const DescriptorModel model = MakeTwoLinkArm(kM1, kL1, kM2, kL2, kTh1, kTh2);
  const problems::MinimalTwoLinkArm mm(kM1, kL1, kM2, kL2);
  Trajectory tr;
  const auto cmp = testing::RunSmooth(model, mm, X0(), Torque, TorqueDot,
                                      Options(c.formulation, c.rtol, c.atol), Grid(0, kTf, 100),
                                      &tr);
  EXPECT_LT(cmp.max_theta_error, kThetaTol);
  EXPECT_LT(cmp.relative_lambda_error(), c.lambda_tol);
  EXPECT_LT(cmp.max_phi, kPhiTol);
  EXPECT_LT(cmp.max_phi_dot, kPhiDotTol);
  // The torque makes a difference (guards against a control that is silently ignored).
  const problems::MinimalTwoLinkArm free_arm(kM1, kL1, kM2, kL2);
  const auto free_ref = problems::SimulateMinimal(free_arm, Zero, X0(), {0.0, kTf});
  EXPECT_GT(std::abs(free_ref.x(0, 1) - tr.q(2, tr.q.cols() - 1)), 0.01);
}

TEST_P(ArmTest, UnforcedArmConservesEnergy) {
  const Case& c = GetParam();
  const DescriptorModel model = MakeTwoLinkArm(kM1, kL1, kM2, kL2, kTh1, kTh2);
  const problems::MinimalTwoLinkArm mm(kM1, kL1, kM2, kL2);
  Trajectory tr;
  testing::RunSmooth(model, mm, X0(), Zero, Zero, Options(c.formulation, c.rtol, c.atol),
                     Grid(0, kTf, 50), &tr);
  const double e0 = model.KineticEnergy(tr.v.col(0)) + model.PotentialEnergy(tr.q.col(0));
  double worst = 0.0;
  for (size_t k = 0; k < tr.t.size(); ++k) {
    const double e = model.KineticEnergy(tr.v.col(k)) + model.PotentialEnergy(tr.q.col(k));
    worst = std::max(worst, std::abs(e - e0));
  }
  EXPECT_LT(worst, 1e-7 * std::abs(e0));
}

// Index 3 at atol 1e-13: at 1e-14 the velocity error test (scaled by h/T) sits at the round-off
// floor of the 1/h^3-conditioned Newton solve, and a round-off change of the initial state
// (sparse instead of dense augmented solve) was enough to make it fail at t = 0.017 (error
// test failing at every h, down to h = 1e-12).
INSTANTIATE_TEST_SUITE_P(
    Formulations, ArmTest,
    ::testing::Values(Case{"ggl", Formulation::kGGL, 1e-10, 1e-12, kLambdaRelTol},
                      Case{"index3", Formulation::kIndex3, 1e-12, 1e-13, kIndex3LambdaRelTol}),
    [](const ::testing::TestParamInfo<Case>& i) { return std::string(i.param.name); });

// Piecewise-constant torques on five segments (uneven, output grid not aligned with them).
TEST(ArmSegments, PiecewiseConstantTorquesMatchMinimalModel) {
  const DescriptorModel model = MakeTwoLinkArm(kM1, kL1, kM2, kL2, kTh1, kTh2);
  const problems::MinimalTwoLinkArm mm(kM1, kL1, kM2, kL2);
  const testing::PiecewiseConstant u({0.0, 0.13, 0.3, 0.55, 0.8, kTf},
                                     {Eigen::Vector2d(3.0, -1.0), Eigen::Vector2d(-2.0, 1.5),
                                      Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(4.0, 2.0),
                                      Eigen::Vector2d(-1.0, -3.0)});
  ForwardIntegrator integrator(model, Options(Formulation::kGGL, 1e-10, 1e-12));
  const ConsistentState s0 =
      integrator.MakeConsistent(0.0, model.InitialPositions(), model.InitialVelocities(), u);
  const std::vector<double> times = Grid(0, kTf, 37);
  Trajectory tr;
  const IntegrationResult r = integrator.Solve(s0, kTf, u, times, nullptr, &tr);
  ASSERT_EQ(r.status, IntegrationStatus::kSuccess) << r.message;
  EXPECT_EQ(integrator.num_segments(), 5);
  std::vector<Eigen::VectorXd> u_ref;
  const Eigen::MatrixXd x_ref = testing::SimulatePiecewise(mm, u, X0(), times, &u_ref);
  const auto cmp = testing::Compare(mm, tr, x_ref, u_ref);
  EXPECT_LT(cmp.max_theta_error, kThetaTol);
  EXPECT_LT(cmp.relative_lambda_error(), kLambdaRelTol);
  EXPECT_LT(cmp.max_phi, kPhiTol);
  EXPECT_LT(cmp.max_phi_dot, kPhiDotTol);
  // Each segment's states satisfy the augmented system: M a - Phi_q^T lambda = f.
  ModelData data = model.CreateData();
  for (int k = 0; k < integrator.num_segments(); ++k) {
    for (const ConsistentState* s :
         {&integrator.segment_begin_state(k), &integrator.segment_end_state(k)}) {
      Eigen::VectorXd uk;
      u.Eval(s->t, k, &uk, nullptr);
      model.CalcDerivatives(s->q, s->v, s->lambda, uk, &data);
      const Eigen::VectorXd res = model.mass_diagonal().cwiseProduct(s->a) -
                                  data.phi_q.transpose() * s->lambda - data.f;
      EXPECT_LT(res.lpNorm<Eigen::Infinity>(), 1e-6) << "segment " << k << " t = " << s->t;
    }
  }
}

}  // namespace
}  // namespace dae
