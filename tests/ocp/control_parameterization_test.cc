// Control parameterisation (PWC / PWL on a uniform grid; the cubic spline in spline_test.cc), the cost terms, and Problem::Validate.
#include <cmath>

#include <gtest/gtest.h>

#include "common/input_error.h"
#include "testing/catalogue_problems.h"
#include "ocp/problem/control_parameterization.h"
#include "ocp/problem/cost_terms.h"
#include "ocp/problem/problem.h"
#include "tests/ocp/random_vector.h"

namespace ocp {
namespace {

constexpr double kExact = 1e-13;

using ocp_test::RandomVector;

// Gauss-Legendre (3 points per interval: exact for the quadratic products of the basis).
double Integrate(const ControlParameterization& p, const std::function<double(double, int)>& f) {
  const double x[3] = {-std::sqrt(0.6), 0.0, std::sqrt(0.6)};
  const double w[3] = {5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0};
  double sum = 0.0;
  for (int k = 0; k < p.intervals(); ++k) {
    const double a = p.nodes()[k], b = p.nodes()[k + 1];
    for (int i = 0; i < 3; ++i) sum += 0.5 * (b - a) * w[i] * f(0.5 * (a + b) + 0.5 * (b - a) * x[i], k);
  }
  return sum;
}

class Parameterization : public ::testing::TestWithParam<ControlKind> {};

TEST_P(Parameterization, GramMatrixIsTheL2InnerProductOfTheBasis) {
  const ControlParameterization p(GetParam(), 2, 0.5, 2.0, 7);
  const int n = p.num_parameters();
  const Eigen::VectorXd c = RandomVector(n, 1), d = RandomVector(n, 2);
  // c^T G d = integral u_c . u_d dt.
  const double l2 = Integrate(p, [&](double t, int k) {
    Eigen::VectorXd uc, ud;
    p.Eval(c, t, k, &uc, nullptr);
    p.Eval(d, t, k, &ud, nullptr);
    return uc.dot(ud);
  });
  EXPECT_NEAR(c.dot(p.ApplyGram(d)), l2, kExact * 10);
  EXPECT_LT((p.ApplyInverseGram(p.ApplyGram(c)) - c).lpNorm<Eigen::Infinity>(), 1e-12);
}

TEST_P(Parameterization, EvalSampleAndBreakpoints) {
  const ControlParameterization p(GetParam(), 1, 0.0, 1.0, 4);
  EXPECT_EQ(p.num_basis(), GetParam() == ControlKind::kPiecewiseConstant ? 4 : 5);
  ASSERT_EQ(p.Breakpoints().size(), 3u);
  EXPECT_DOUBLE_EQ(p.Breakpoints()[0], 0.25);
  EXPECT_EQ(p.IntervalOf(0.25), 1);  // a node belongs to the interval on its right
  EXPECT_EQ(p.IntervalOf(1.0), 3);
  const Eigen::VectorXd c = p.Interpolate([](double t) { return Eigen::VectorXd::Constant(1, 2 * t); });
  Eigen::VectorXd u, ud;
  p.Eval(c, 0.3, 1, &u, &ud);
  if (GetParam() == ControlKind::kPiecewiseLinear) {
    EXPECT_NEAR(u[0], 0.6, kExact);  // linear functions are reproduced exactly
    EXPECT_NEAR(ud[0], 2.0, kExact);
  } else {
    EXPECT_NEAR(u[0], 2 * 0.375, kExact);  // value at the interval midpoint
    EXPECT_EQ(ud[0], 0.0);
  }
  const Eigen::MatrixXd s = p.Sample(c, {0.0, 0.3, 1.0});
  EXPECT_NEAR(s(0, 1), u[0], kExact);
}

TEST_P(Parameterization, BoundsExpandPerInput) {
  const ControlParameterization p(GetParam(), 2, 0.0, 1.0, 3);
  const Eigen::VectorXd lo = p.ExpandBounds(Eigen::Vector2d(-1, -2), -INFINITY);
  for (int k = 0; k < p.num_basis(); ++k) {
    EXPECT_EQ(lo[p.index(k, 0)], -1);
    EXPECT_EQ(lo[p.index(k, 1)], -2);
  }
  EXPECT_TRUE(std::isinf(p.ExpandBounds(Eigen::VectorXd(), INFINITY)[0]));
}

INSTANTIATE_TEST_SUITE_P(Kinds, Parameterization,
                         ::testing::Values(ControlKind::kPiecewiseConstant,
                                           ControlKind::kPiecewiseLinear));

TEST(ControlKind, NamesRoundTrip) {
  for (ControlKind k : {ControlKind::kPiecewiseConstant, ControlKind::kPiecewiseLinear,
                        ControlKind::kCubicSpline}) {
    ControlKind parsed;
    ASSERT_TRUE(ParseControlKind(ControlKindName(k), &parsed));
    EXPECT_EQ(parsed, k);
  }
  ControlKind k;
  ASSERT_TRUE(ParseControlKind("spline", &k));
  EXPECT_EQ(k, ControlKind::kCubicSpline);
  EXPECT_STREQ(ControlKindName(ControlKind::kCubicSpline), "cubic_spline");
  EXPECT_FALSE(ParseControlKind("cubic", &k));
  EXPECT_THROW(ControlParameterization(ControlKind::kPiecewiseLinear, 1, 0.0, 1.0, 0),
               common::InputError);
}

// Every cost gradient against central differences of the cost itself.
TEST(CostTerms, GradientsMatchDifferences) {
  const Problem problem = MakeCatalogueProblem("MP-3b");
  std::vector<RunningTerm> running = problem.running_cost;
  running.push_back(CoordinateTracking(*problem.model, {"link1.theta", "link2.x"},
                                       Eigen::Vector2d(2.0, 3.0), Eigen::Vector2d(0.5, -0.1)));
  running.push_back(VelocityTracking(*problem.model, {"link2.omega"}, Eigen::VectorXd::Constant(1, 4.0),
                                     Eigen::VectorXd::Constant(1, 1.0)));
  const CostFunctional cost(running, problem.terminal_cost, 6, 4, 2);
  const Eigen::VectorXd q = RandomVector(6, 1), v = RandomVector(6, 2), l = 10 * RandomVector(4, 3), u = RandomVector(2, 4);
  Eigen::VectorXd gq, gv, gl, gu, hq, hv;
  cost.RunningGradient(q, v, l, u, &gq, &gv, &gl, &gu);
  cost.TerminalGradient(q, v, &hq, &hv);
  const double h = 1e-6;
  auto check = [&](const Eigen::VectorXd& x, const Eigen::VectorXd& grad,
                   const std::function<double(const Eigen::VectorXd&)>& f) {
    for (int i = 0; i < x.size(); ++i) {
      Eigen::VectorXd xp = x, xm = x;
      xp[i] += h;
      xm[i] -= h;
      EXPECT_NEAR(grad[i], (f(xp) - f(xm)) / (2 * h), 1e-7 * std::max(1.0, std::abs(grad[i])));
    }
  };
  check(q, gq, [&](const Eigen::VectorXd& x) { return cost.Running(x, v, l, u); });
  check(v, gv, [&](const Eigen::VectorXd& x) { return cost.Running(q, x, l, u); });
  check(l, gl, [&](const Eigen::VectorXd& x) { return cost.Running(q, v, x, u); });
  check(u, gu, [&](const Eigen::VectorXd& x) { return cost.Running(q, v, l, x); });
  check(q, hq, [&](const Eigen::VectorXd& x) { return cost.Terminal(x, v); });
  check(v, hv, [&](const Eigen::VectorXd& x) { return cost.Terminal(q, x); });
  // W lambda' for the quadratic lambda terms (0.1 |lambda|^2 / 2 per docs/catalogue.md's r/2).
  const Eigen::VectorXd rate = cost.LambdaGradientRate(Eigen::VectorXd::Ones(4));
  EXPECT_NEAR(rate[0], 0.1, kExact);
  EXPECT_TRUE(cost.depends_on_lambda());
}

TEST(CostTerms, PendulumCostAtRestIsTheCatalogues) {
  // r = u^2 + lambda1^2 + lambda2^2, so g = r / 2; h = 100/2 |q - q_d|^2 + 100/2 |v|^2.
  const Problem problem = MakeCatalogueProblem("PD-2b");
  const CostFunctional cost = problem.MakeCost();
  const Eigen::Vector3d q(0.1, -0.9, -1.2), v(0.3, 0.2, -0.5);
  const Eigen::Vector2d l(3.0, 4.0);
  const Eigen::VectorXd u = Eigen::VectorXd::Constant(1, 2.0);
  EXPECT_NEAR(cost.Running(q, v, l, u), 0.5 * (4.0 + 9.0 + 16.0), kExact);
  const double th = -1.57;
  const Eigen::Vector3d qd(std::cos(th), std::sin(th), th);
  EXPECT_NEAR(cost.Terminal(q, v), 50.0 * (q - qd).squaredNorm() + 50.0 * v.squaredNorm(), 1e-12);
}

TEST(ProblemValidation, NamesTheCulprit) {
  Problem p = MakeCatalogueProblem("PD-2b");
  EXPECT_NO_THROW(p.Validate());

  Problem bad = p;
  bad.running_cost.push_back(RunningTerm{"oops", Variable::kMultiplier, {7}, Eigen::VectorXd::Ones(1), {}});
  try {
    bad.Validate();
    FAIL() << "no common::InputError";
  } catch (const common::InputError& e) {
    EXPECT_EQ(e.where(), "cost term 'oops'");
  }
  bad = p;
  bad.running_cost[0].weights[0] = -1.0;
  EXPECT_THROW(bad.Validate(), common::InputError);
  bad = p;
  bad.tf = 0.0;
  EXPECT_THROW(bad.Validate(), common::InputError);
  bad = p;
  bad.control.lower = Eigen::VectorXd::Constant(1, 1.0);  // initial guess 0 outside [1, inf)
  EXPECT_THROW(bad.Validate(), common::InputError);
  bad = p;
  bad.q0 = Eigen::VectorXd::Zero(2);
  EXPECT_THROW(bad.Validate(), common::InputError);
  bad = p;
  bad.terminal_cost.push_back(TerminalTerm{"lam", Variable::kMultiplier, {0}, Eigen::VectorXd::Ones(1), {}});
  EXPECT_THROW(bad.Validate(), common::InputError);
  EXPECT_THROW(ReactionSquares(*p.model, "hinge", 1.0), common::InputError);
  EXPECT_THROW(TerminalCoordinates(*p.model, {"rod.z"}, Eigen::VectorXd::Ones(1), Eigen::VectorXd()),
               common::InputError);
  EXPECT_THROW(MakeCatalogueProblem("XY-1"), common::InputError);
}

TEST(Catalogue, EveryProblemValidates) {
  for (const std::string& id : CatalogueProblemIds()) {
    if (id == "CH-32" || id == "CH-64") continue;  // valid too, just larger models
    EXPECT_NO_THROW(MakeCatalogueProblem(id, ControlKind::kPiecewiseConstant, 5).Validate()) << id;
  }
}

}  // namespace
}  // namespace ocp
