// Forward integration of the pendulum PD-2a (docs/catalogue.md §3) against the minimal-coordinate
// model (problems::MinimalPendulum, CVODE at rtol 1e-12), for the default formulation (GGL) at rtol
// 1e-10 and for index 3, which reaches the theta tolerance only at rtol 1e-12 and the multipliers
// only to ~1e-4 relative (docs/benchmarks.md §2).
#include <cmath>

#include <gtest/gtest.h>

#include "testing/catalogue_models.h"
#include "dae/forward_integrator.h"
#include "problems/minimal/minimal_pendulum.h"
#include "tests/dae/forward_test_util.h"

namespace dae {
namespace {

using testing::Grid;
using testing::Options;

constexpr double kM = 10.0, kL = 1.0, kTheta0 = -0.5236, kOmega0 = 1.0, kTf = 1.0;
// Tolerances by what is checked (task: theta 1e-7 abs, lambda 1e-6 relative to max |lambda|,
// constraint drift 1e-10 / 1e-8).
constexpr double kThetaTol = 1e-7;
constexpr double kLambdaRelTol = 1e-6;
constexpr double kPhiTol = 1e-10;
constexpr double kPhiDotTol = 1e-8;
// Index 3 at rtol 1e-12 (measured: theta <= 3.5e-9, lambda <= 3.2e-5 relative).
constexpr double kIndex3LambdaRelTol = 1e-4;

Eigen::VectorXd X0() { return Eigen::Vector2d(kTheta0, kOmega0); }
Eigen::VectorXd Zero(double) { return Eigen::VectorXd::Zero(1); }
Eigen::VectorXd Sine(double t) { return Eigen::VectorXd::Constant(1, 5.0 * std::sin(3.0 * t)); }
Eigen::VectorXd SineDot(double t) { return Eigen::VectorXd::Constant(1, 15.0 * std::cos(3.0 * t)); }

struct Case {
  const char* name;
  Formulation formulation;
  double rtol, atol, lambda_tol;
};

class PendulumTest : public ::testing::TestWithParam<Case> {};

TEST_P(PendulumTest, FreeSwingMatchesMinimalModel) {
  const Case& c = GetParam();
  const DescriptorModel model = MakePendulum(kM, kL, kTheta0, kOmega0);
  const problems::MinimalPendulum mm(kM, kL);
  const auto cmp = testing::RunSmooth(model, mm, X0(), Zero, Zero,
                                      Options(c.formulation, c.rtol, c.atol), Grid(0, kTf, 100));
  ExpectMatchesMinimalModel(cmp, c.lambda_tol);
}

TEST_P(PendulumTest, SinusoidalTorqueMatchesMinimalModel) {
  const Case& c = GetParam();
  const DescriptorModel model = MakePendulum(kM, kL, kTheta0, kOmega0);
  const problems::MinimalPendulum mm(kM, kL);
  const auto cmp = testing::RunSmooth(model, mm, X0(), Sine, SineDot,
                                      Options(c.formulation, c.rtol, c.atol), Grid(0, kTf, 100));
  EXPECT_LT(cmp.max_theta_error, kThetaTol);
  EXPECT_LT(cmp.relative_lambda_error(), c.lambda_tol);
  EXPECT_LT(cmp.max_phi, kPhiTol);
  EXPECT_LT(cmp.max_phi_dot, kPhiDotTol);
}

TEST_P(PendulumTest, UnforcedSwingConservesEnergy) {
  const Case& c = GetParam();
  const DescriptorModel model = MakePendulum(kM, kL, kTheta0, kOmega0);
  const problems::MinimalPendulum mm(kM, kL);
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
  // And the descriptor energy is the minimal model's.
  EXPECT_NEAR(e0, mm.Energy(X0()), 1e-9 * std::abs(e0));
}

INSTANTIATE_TEST_SUITE_P(
    Formulations, PendulumTest,
    ::testing::Values(Case{"ggl", Formulation::kGGL, 1e-10, 1e-12, kLambdaRelTol},
                      Case{"index3", Formulation::kIndex3, 1e-12, 1e-14, kIndex3LambdaRelTol}),
    [](const ::testing::TestParamInfo<Case>& i) { return std::string(i.param.name); });

// A piecewise-constant torque with three breakpoints: the integration restarts at each, lambda
// and a jump there (right limits reported), and the solution matches the minimal model
// integrated segment by segment.
TEST(PendulumSegments, PiecewiseConstantTorqueMatchesMinimalModel) {
  const DescriptorModel model = MakePendulum(kM, kL, kTheta0, kOmega0);
  const problems::MinimalPendulum mm(kM, kL);
  const testing::PiecewiseConstant u(
      {0.0, 0.25, 0.5, 0.75, kTf},
      {Eigen::VectorXd::Constant(1, 20.0), Eigen::VectorXd::Constant(1, -10.0),
       Eigen::VectorXd::Constant(1, 0.0), Eigen::VectorXd::Constant(1, 35.0)});
  ForwardIntegrator integrator(model, Options(Formulation::kGGL, 1e-10, 1e-12));
  const ConsistentState s0 =
      integrator.MakeConsistent(0.0, model.InitialPositions(), model.InitialVelocities(), u);
  const std::vector<double> times = Grid(0, kTf, 40);  // contains the breakpoints
  Trajectory tr;
  const IntegrationResult r = integrator.Solve(s0, kTf, u, times, nullptr, &tr);
  ASSERT_EQ(r.status, IntegrationStatus::kSuccess) << r.message;
  EXPECT_EQ(integrator.num_segments(), 4);

  std::vector<Eigen::VectorXd> u_ref;
  const Eigen::MatrixXd x_ref = testing::SimulatePiecewise(mm, u, X0(), times, &u_ref);
  const auto cmp = testing::Compare(mm, tr, x_ref, u_ref);
  EXPECT_LT(cmp.max_theta_error, kThetaTol);
  EXPECT_LT(cmp.relative_lambda_error(), kLambdaRelTol);
  EXPECT_LT(cmp.max_phi, kPhiTol);
  EXPECT_LT(cmp.max_phi_dot, kPhiDotTol);
  for (int k = 0; k < tr.u.cols(); ++k) EXPECT_EQ(tr.u(0, k), u_ref[k][0]) << "t = " << tr.t[k];

  // At each breakpoint q, v are continuous and lambda jumps (the torque jumps by 30, 10, 35).
  for (int k = 0; k + 1 < integrator.num_segments(); ++k) {
    const ConsistentState& left = integrator.segment_end_state(k);
    const ConsistentState& right = integrator.segment_begin_state(k + 1);
    EXPECT_DOUBLE_EQ(left.t, integrator.segment_begin(k + 1));
    EXPECT_LT((left.q - right.q).lpNorm<Eigen::Infinity>(), 1e-10);
    EXPECT_LT((left.v - right.v).lpNorm<Eigen::Infinity>(), 1e-8);
    EXPECT_GT((left.lambda - right.lambda).norm(), 1.0);
    EXPECT_GT(std::abs(left.a[2] - right.a[2]), 0.5);  // 3 du / (4 m l^2)
  }
}

// The running cost is integrated by IDAS quadrature: integral of u^2 + omega^2 over [0, tf],
// checked against the closed form for u^2 and against Simpson's rule on the minimal model's
// omega(t) (CVODE, fine grid) for omega^2.
class CostIntegrand : public QuadratureIntegrand {
 public:
  int size() const override { return 2; }
  void Eval(double, const Eigen::VectorXd&, const Eigen::VectorXd& v, const Eigen::VectorXd&,
            const Eigen::VectorXd& u, Eigen::VectorXd* out) const override {
    out->resize(2);
    (*out)[0] = u.squaredNorm();
    (*out)[1] = v[2] * v[2];
  }
};

TEST(PendulumQuadrature, RunningCostIntegrals) {
  const DescriptorModel model = MakePendulum(kM, kL, kTheta0, kOmega0);
  const problems::MinimalPendulum mm(kM, kL);
  FunctionControl u(1, Sine, SineDot);
  ForwardIntegrator integrator(model, Options(Formulation::kGGL, 1e-10, 1e-12));
  const ConsistentState s0 =
      integrator.MakeConsistent(0.0, model.InitialPositions(), model.InitialVelocities(), u);
  CostIntegrand cost;
  Trajectory tr;
  const IntegrationResult r = integrator.Solve(s0, kTf, u, {0.0, kTf}, &cost, &tr);
  ASSERT_EQ(r.status, IntegrationStatus::kSuccess) << r.message;
  ASSERT_EQ(tr.quadratures.size(), 2u);
  // integral_0^1 25 sin^2(3t) dt = 25 (1/2 - sin(6)/12)
  EXPECT_NEAR(tr.quadratures[0], 25.0 * (0.5 - std::sin(6.0) / 12.0), 1e-8);
  // Composite Simpson on 2000 intervals of the minimal solution (error ~1e-13).
  const int n = 2000;
  const std::vector<double> times = Grid(0, kTf, n);
  const problems::MinimalSolution ref = problems::SimulateMinimal(mm, Sine, X0(), times);
  double simpson = 0.0;
  for (int k = 0; k <= n; ++k) {
    const double w = (k == 0 || k == n) ? 1.0 : (k % 2 ? 4.0 : 2.0);
    simpson += w * ref.x(1, k) * ref.x(1, k);
  }
  simpson *= (kTf / n) / 3.0;
  EXPECT_NEAR(tr.quadratures[1], simpson, 1e-8 * simpson);
}

// The IDAS memory of a segment is created once and re-initialised on later calls: a second
// Solve reproduces the first exactly; one with adjoint recording (IDASolveF) takes a slightly
// different step sequence and agrees to the integration tolerance.
TEST(PendulumReuse, SecondSolveReproducesTheFirst) {
  const DescriptorModel model = MakePendulum(kM, kL, kTheta0, kOmega0);
  const testing::PiecewiseConstant u(
      {0.0, 0.4, kTf}, {Eigen::VectorXd::Constant(1, 5.0), Eigen::VectorXd::Constant(1, -5.0)});
  ForwardIntegrator integrator(model, Options(Formulation::kGGL, 1e-9, 1e-11));
  const ConsistentState s0 =
      integrator.MakeConsistent(0.0, model.InitialPositions(), model.InitialVelocities(), u);
  const std::vector<double> times = Grid(0, kTf, 10);
  Trajectory a, b, c;
  ASSERT_EQ(integrator.Solve(s0, kTf, u, times, nullptr, &a).status, IntegrationStatus::kSuccess);
  void* mem0 = integrator.segment_memory(0);
  ASSERT_EQ(integrator.Solve(s0, kTf, u, times, nullptr, &b).status, IntegrationStatus::kSuccess);
  EXPECT_EQ(integrator.segment_memory(0), mem0);
  EXPECT_EQ((a.q - b.q).lpNorm<Eigen::Infinity>(), 0.0);
  EXPECT_EQ((a.lambda - b.lambda).lpNorm<Eigen::Infinity>(), 0.0);
  EXPECT_EQ(a.stats.steps, b.stats.steps);
  EXPECT_GT(b.stats.steps, 0);
  EXPECT_GT(b.stats.jacobian_evals, 0);
  EXPECT_GE(b.stats.factorizations, b.stats.jacobian_evals);

  ASSERT_EQ(integrator.Solve(s0, kTf, u, times, nullptr, &c, /*record_for_adjoint=*/true).status,
            IntegrationStatus::kSuccess);
  EXPECT_EQ(integrator.num_segments(), 2);
  EXPECT_LT((a.q - c.q).lpNorm<Eigen::Infinity>(), 1e-8);
  EXPECT_LT((a.lambda - c.lambda).lpNorm<Eigen::Infinity>(),
            1e-5 * a.lambda.lpNorm<Eigen::Infinity>());
  // The end state of the last segment is the trajectory's last column.
  const ConsistentState& end = integrator.segment_end_state(1);
  EXPECT_DOUBLE_EQ(end.t, kTf);
  EXPECT_EQ((end.q - c.q.col(times.size() - 1)).lpNorm<Eigen::Infinity>(), 0.0);
}

}  // namespace
}  // namespace dae
