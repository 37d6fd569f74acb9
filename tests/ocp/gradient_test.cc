// The adjoint gradient against central finite differences (Richardson-extrapolated) and the
// Taylor test, on PD-2b and MP-3b (reaction forces in the running cost, terminal penalties on
// all coordinates and velocities), at smooth non-optimal controls, piecewise constant and
// piecewise linear, N = 10, rtol 1e-11. Then what the projections of docs/design.md §4.2, §4.3 buy.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "testing/catalogue_problems.h"
#include "ocp/objective/gradient_check.h"
#include "ocp/objective/ocp_objective.h"
#include "tests/ocp/smooth_control.h"

namespace ocp {
namespace {

using ocp_test::SmoothControl;

constexpr double kGradientTolerance = 1e-6;  // max |g - g_fd| / max |g_fd|
constexpr double kSlopeTolerance = 0.2;      // Taylor remainder slope 2 +- this
constexpr double kWrong = 1e-3;              // "measurably wrong"

dae::IntegratorOptions Tight(dae::Formulation f = dae::Formulation::kGGL) {
  dae::IntegratorOptions o;
  o.formulation = f;
  // J's integration noise (~1e-10 relative at rtol 1e-10) over the FD step must stay well below
  // 1e-6 of the gradient: rtol 1e-11 leaves two orders of margin.
  o.rtol = 1e-11;
  o.atol = 1e-13;
  return o;
}

struct Case {
  const char* id;
  ControlKind kind;
  double a, b;       // the control
  double fd_step;    // relative FD step: h ~ 0.05 .. 0.15 absolute
  double direction;  // Taylor direction scale
};

GradientCheckReport Check(const Case& c, const AdjointOptions& adjoint = AdjointOptions(),
                          bool taylor = true, std::vector<int> components = {}) {
  const Problem problem = MakeCatalogueProblem(c.id, c.kind, 10);
  OcpObjective obj(problem, Tight(), adjoint);
  GradientCheckOptions o;
  o.fd_step = c.fd_step;
  o.direction_scale = c.direction;
  o.components = components;
  // Three decades and more of e; R(e) from ~1e2 down to ~1e-4, well above the noise of J.
  if (taylor)
    o.taylor_steps = {1.0, 0.3, 0.1, 0.03, 0.01, 0.003, 0.001};
  else
    o.taylor_steps.clear();
  return CheckGradient(&obj, SmoothControl(obj, c.a, c.b), o);
}

class GradientCase : public ::testing::TestWithParam<Case> {};

TEST_P(GradientCase, MatchesFiniteDifferencesAndTaylorSlopeIsTwo) {
  const GradientCheckReport r = Check(GetParam());
  std::printf("%s %s\n%s", GetParam().id, ControlKindName(GetParam().kind), r.log.c_str());
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_LT(r.max_relative_error, kGradientTolerance);
  EXPECT_NEAR(r.taylor_slope, 2.0, kSlopeTolerance);
}

INSTANTIATE_TEST_SUITE_P(
    Catalogue, GradientCase,
    ::testing::Values(Case{"PD-2b", ControlKind::kPiecewiseLinear, 20.0, 10.0, 5e-3, 10.0},
                      Case{"PD-2b", ControlKind::kPiecewiseConstant, 20.0, 10.0, 5e-3, 10.0},
                      Case{"MP-3b", ControlKind::kPiecewiseLinear, 0.5, 2.0, 3e-2, 2.0},
                      Case{"MP-3b", ControlKind::kPiecewiseConstant, 0.5, 2.0, 3e-2, 2.0}),
    [](const ::testing::TestParamInfo<Case>& info) {
      return std::string(info.param.id[0] == 'P' ? "PD2b" : "MP3b") +
             (info.param.kind == ControlKind::kPiecewiseLinear ? "Linear" : "Constant");
    });

// Index 3: the same adjoint machinery (a_lambda from the acceleration-level condition) against
// the GGL finite differences; limited by the index-3 forward accuracy (J differs from GGL's by
// ~1e-7 relative at rtol 1e-10).
TEST(IndexThree, GradientAgreesWithTheGglFiniteDifferences) {
  for (const Case& c : {Case{"PD-2b", ControlKind::kPiecewiseLinear, 20.0, 10.0, 5e-3, 10.0},
                        Case{"PD-2b", ControlKind::kPiecewiseConstant, 20.0, 10.0, 5e-3, 10.0},
                        Case{"MP-3b", ControlKind::kPiecewiseLinear, 0.5, 2.0, 3e-2, 2.0}}) {
    const GradientCheckReport ggl = Check(c, AdjointOptions(), false);
    ASSERT_TRUE(ggl.ok) << ggl.error;
    const Problem problem = MakeCatalogueProblem(c.id, c.kind, 10);
    dae::IntegratorOptions o = Tight(dae::Formulation::kIndex3);
    o.rtol = 1e-10;
    o.atol = 1e-12;
    OcpObjective obj(problem, o);
    double j = 0;
    Eigen::VectorXd g;
    std::string error;
    ASSERT_TRUE(obj.Evaluate(SmoothControl(obj, c.a, c.b), &j, &g, &error)) << error;
    const double e = (g - ggl.fd_gradient).lpNorm<Eigen::Infinity>() /
                     ggl.fd_gradient.lpNorm<Eigen::Infinity>();
    std::printf("%s %s index 3 (rtol 1e-10): gradient error %.2e, J - J_ggl = %.2e relative, "
                "forward/backward steps %ld/%ld\n",
                c.id, ControlKindName(c.kind), e, (j - ggl.cost) / ggl.cost,
                obj.forward_stats().steps, obj.backward_stats().steps);
    EXPECT_LT(e, 5e-6);
  }
}

// Tracking terms on coordinates and velocities (the remaining running-cost kinds), zero at the
// initial state (the running-cost scale must not divide by that zero), no terminal cost.
TEST(Tracking, GradientOfCoordinateAndVelocityTrackingMatchesDifferences) {
  Problem problem = MakeCatalogueProblem("PD-2a", ControlKind::kPiecewiseLinear, 5);
  problem.running_cost.clear();
  problem.running_cost.push_back(CoordinateTracking(*problem.model, {"rod.theta", "rod.x"},
                                                    Eigen::Vector2d(10.0, 5.0),
                                                    Eigen::Vector2d(-0.5236, std::cos(-0.5236))));
  problem.running_cost.push_back(VelocityTracking(*problem.model, {"rod.omega"},
                                                  Eigen::VectorXd::Constant(1, 2.0),
                                                  Eigen::VectorXd::Constant(1, 1.0)));
  OcpObjective obj(problem, Tight());
  GradientCheckOptions g;
  g.fd_step = 3e-2;  // the gradient is ~0.05 for J ~ 12: a larger step keeps J's noise out
  g.taylor_steps.clear();
  const GradientCheckReport r = CheckGradient(&obj, Eigen::VectorXd::Zero(6), g);
  ASSERT_TRUE(r.ok) << r.error;
  std::printf("tracking terms: J = %.6e, gradient error %.2e\n", r.cost, r.max_relative_error);
  EXPECT_GT(r.cost, 0.0);
  EXPECT_LT(r.max_relative_error, kGradientTolerance);
}

// Piecewise-linear u without restarts at the nodes (the forward integrator crosses them with
// IDAS's history; one backward problem for the whole horizon, no jump needed for GGL).
TEST(NoRestarts, GradientMatchesFiniteDifferences) {
  // MP-3b against central differences first (the same control and step as its restart case).
  {
    const Problem mp = MakeCatalogueProblem("MP-3b", ControlKind::kPiecewiseLinear, 10);
    dae::IntegratorOptions o = Tight();
    o.restart_at_continuous_breakpoints = false;
    OcpObjective obj(mp, o);
    GradientCheckOptions g;
    g.fd_step = 3e-2;
    g.taylor_steps.clear();
    const GradientCheckReport r = CheckGradient(&obj, SmoothControl(obj, 0.5, 2.0), g);
    ASSERT_TRUE(r.ok) << r.error;
    std::printf("MP-3b PWL without restarts: gradient error %.2e, %d forward segment(s)\n",
                r.max_relative_error, obj.integrator().num_segments());
    EXPECT_EQ(obj.integrator().num_segments(), 1);
    EXPECT_LT(r.max_relative_error, kGradientTolerance);
  }
  const Problem problem = MakeCatalogueProblem("PD-2b", ControlKind::kPiecewiseLinear, 10);
  dae::IntegratorOptions o = Tight();
  o.restart_at_continuous_breakpoints = false;
  o.checkpoint_steps = 5000;  // all steps in memory: no re-integration (see below)
  OcpObjective obj(problem, o);
  GradientCheckOptions g;
  g.fd_step = 5e-3;
  g.taylor_steps.clear();
  const GradientCheckReport r = CheckGradient(&obj, SmoothControl(obj, 20.0, 10.0), g);
  ASSERT_TRUE(r.ok) << r.error;
  std::printf("PD-2b PWL without restarts: gradient error %.2e, %d forward segment(s)\n",
              r.max_relative_error, obj.integrator().num_segments());
  EXPECT_EQ(obj.integrator().num_segments(), 1);
  EXPECT_LT(r.max_relative_error, kGradientTolerance);

  // The default checkpoint interval: IDAS re-integrates the forward problem between
  // checkpoints, and since it reproduces the recorded steps (fresh KLU factorizations while
  // recording) the gradient is the one of the all-in-memory run.
  o.checkpoint_steps = 100;
  OcpObjective reintegrated(problem, o);
  double j = 0;
  Eigen::VectorXd grad;
  std::string error;
  ASSERT_TRUE(reintegrated.Evaluate(SmoothControl(reintegrated, 20.0, 10.0), &j, &grad, &error))
      << error;
  EXPECT_GT(reintegrated.forward_stats().steps, 3 * o.checkpoint_steps);
  EXPECT_LT((grad - r.gradient).lpNorm<Eigen::Infinity>(),
            1e-10 * r.gradient.lpNorm<Eigen::Infinity>());
}

// At the problem files' settings (N = 100, GGL, rtol 1e-9, atol 1e-11) and a control whose
// slope jumps at every node: the gradient with merged segments (one segment, thousands of steps
// across 99 nodes, IDAS's re-integration between checkpoints) against the one with restarts at
// every node and against a tight reference (restarts, rtol 1e-11), max |dg| / max |g|.
// Measured: PD-2b merged 1.6e-8, restarts 3.8e-8; MP-3b merged 7.3e-8, restarts 1.5e-7.
TEST(NoRestarts, GradientAtTheProblemFilesSettingsMatchesRestartsAndATightReference) {
  for (const char* id : {"PD-2b", "MP-3b"}) {
    const Problem problem = MakeCatalogueProblem(id, ControlKind::kPiecewiseLinear, 100);
    dae::IntegratorOptions o;
    o.rtol = 1e-9;
    o.atol = 1e-11;
    auto gradient = [&](const dae::IntegratorOptions& opts, int* segments) {
      OcpObjective obj(problem, opts);
      const auto& p = obj.parameterization();
      Eigen::VectorXd c(p.num_parameters());
      for (int k = 0; k < p.num_basis(); ++k)
        for (int j = 0; j < p.nu(); ++j)
          c[p.index(k, j)] = 5.0 * std::sin(2.0 * M_PI * k / (p.num_basis() - 1) + j);
      double cost = 0;
      Eigen::VectorXd g;
      std::string error;
      EXPECT_TRUE(obj.Evaluate(c, &cost, &g, &error)) << id << ": " << error;
      *segments = obj.integrator().num_segments();
      return g;
    };
    int segments = 0;
    const Eigen::VectorXd restart = gradient(o, &segments);
    EXPECT_EQ(segments, 100);
    dae::IntegratorOptions merged_options = o;
    merged_options.restart_at_continuous_breakpoints = false;
    const Eigen::VectorXd merged = gradient(merged_options, &segments);
    EXPECT_EQ(segments, 1);
    dae::IntegratorOptions tight = o;
    tight.rtol = 1e-11;
    tight.atol = 1e-13;
    const Eigen::VectorXd reference = gradient(tight, &segments);
    const double scale = reference.lpNorm<Eigen::Infinity>();
    const double e_merged = (merged - reference).lpNorm<Eigen::Infinity>() / scale;
    const double e_restart = (restart - reference).lpNorm<Eigen::Infinity>() / scale;
    const double e_between = (merged - restart).lpNorm<Eigen::Infinity>() / scale;
    std::printf("%s N = 100, rtol 1e-9: gradient error merged %.2e, restarts %.2e, between %.2e\n",
                id, e_merged, e_restart, e_between);
    EXPECT_LT(e_merged, 2e-7) << id;
    EXPECT_LT(e_restart, 3e-7) << id;
    EXPECT_LT(e_between, 3e-7) << id;
  }
}

// Consistent values but projected along the wrong directions (Euclidean, no Phidot_q term):
// measurably wrong at tf, like naive transversality (docs/design.md §4.2).
TEST(Projections, EuclideanTerminalValuesGiveAWrongGradient) {
  AdjointOptions a;
  a.terminal = AdjointProjection::kEuclidean;
  for (const Case& c : {Case{"PD-2b", ControlKind::kPiecewiseLinear, 20.0, 10.0, 5e-3, 10.0},
                        Case{"MP-3b", ControlKind::kPiecewiseLinear, 0.5, 2.0, 3e-2, 2.0}}) {
    const GradientCheckReport r = Check(c, a, false, {0, 5, 9});
    ASSERT_TRUE(r.ok) << r.error;
    std::printf("%s: Euclidean terminal projection, gradient error %.3e\n", c.id,
                r.max_relative_error);
    EXPECT_GT(r.max_relative_error, kWrong);
  }
}

// Naive transversality is inconsistent with the adjoint constraints: IDAS cannot even start.
TEST(Projections, NaiveTerminalValuesAreInconsistent) {
  AdjointOptions a;
  a.terminal = AdjointProjection::kNone;
  const Problem problem = MakeCatalogueProblem("PD-2b", ControlKind::kPiecewiseLinear, 10);
  OcpObjective obj(problem, Tight(), a);
  double j = 0;
  Eigen::VectorXd g;
  std::string error;
  EXPECT_FALSE(obj.Evaluate(SmoothControl(obj, 20.0, 10.0), &j, &g, &error));
  std::printf("naive transversality: %s\n", error.c_str());
  EXPECT_GT(obj.last_adjoint_result().max_projection_residual, 1.0);
}

// Piecewise-constant u: lambda jumps at every node, so the adjoint must be re-projected there.
TEST(Projections, BreakpointReprojectionMattersForPiecewiseConstantControls) {
  const Case c{"PD-2b", ControlKind::kPiecewiseConstant, 20.0, 10.0, 3e-3, 10.0};
  AdjointOptions euclid;
  euclid.breakpoints = AdjointProjection::kEuclidean;
  const GradientCheckReport r = Check(c, euclid, false, {2, 5, 8});
  ASSERT_TRUE(r.ok) << r.error;
  std::printf("PWC, Euclidean breakpoint projection: gradient error %.3e\n", r.max_relative_error);
  EXPECT_GT(r.max_relative_error, kWrong);

  AdjointOptions none;
  none.breakpoints = AdjointProjection::kNone;
  const Problem problem = MakeCatalogueProblem(c.id, c.kind, 10);
  OcpObjective obj(problem, Tight(), none);
  double j = 0;
  Eigen::VectorXd g;
  std::string error;
  EXPECT_FALSE(obj.Evaluate(SmoothControl(obj, c.a, c.b), &j, &g, &error));
  std::printf("PWC, no breakpoint projection: %s\n", error.c_str());
}

// GGL with piecewise-linear u: lambda is continuous at the nodes, so the consistent jump is zero
// and skipping the re-projection changes nothing (docs/design.md §4.3: only r jumps, and for GGL's
// adjoint the velocity-level condition G a_q = 0 does not involve lambda').
TEST(Projections, NoJumpForGglWithPiecewiseLinearControls) {
  const Case c{"PD-2b", ControlKind::kPiecewiseLinear, 20.0, 10.0, 3e-3, 10.0};
  const Problem problem = MakeCatalogueProblem(c.id, c.kind, 10);
  AdjointOptions none;
  none.breakpoints = AdjointProjection::kNone;
  OcpObjective with(problem, Tight()), without(problem, Tight(), none);
  const Eigen::VectorXd u = SmoothControl(with, c.a, c.b);
  double j1, j2;
  Eigen::VectorXd g1, g2;
  std::string e;
  ASSERT_TRUE(with.Evaluate(u, &j1, &g1, &e)) << e;
  ASSERT_TRUE(without.Evaluate(u, &j2, &g2, &e)) << e;
  EXPECT_LT((g1 - g2).lpNorm<Eigen::Infinity>() / g1.lpNorm<Eigen::Infinity>(), 1e-7);
}

}  // namespace
}  // namespace ocp
