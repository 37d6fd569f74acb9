// The sliding masses (Suh 5.1, docs/catalogue.md §2) solved by ocp::Solve from Suh's initial guess
// u = 10: SM-1a and SM-1b have u* = 0 (and lambda_tie* = 0), SM-1c is linear-quadratic with an
// exact solution computed here from the Hamiltonian matrix exponential. No terminal transient:
// u is compared over the whole horizon, its last 5 % included.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>
#include <unsupported/Eigen/MatrixFunctions>

#include "testing/catalogue_problems.h"
#include "ocp/solve.h"

namespace ocp {
namespace {

constexpr double kZeroTolerance = 1e-6;     // max |u|, max |lambda_tie| at u* = 0
constexpr double kCostTolerance = 1e-6;     // relative J error, SM-1c
constexpr double kControlTolerance = 1e-3;  // max |u - u*| over [0, tf], SM-1c
constexpr int kTie = 4;  // lambda = [guide1.fn, guide1.m, guide2.fn, guide2.m, tie.f]

SolverOptions Options(Method method) {
  SolverOptions o;
  o.method = method;
  o.integrator.rtol = 1e-9;
  o.integrator.atol = 1e-11;
  o.gradient_tolerance = 1e-8;
  return o;
}

// SM-1c in minimal form: x1 = x2 = x, M x'' + K x = u with M = m1 + m2, K = k1 + k2, and the
// tie force (m2 x'' + k2 x - lambda = 0) lambda = (m2/M) u + (k2 - m2 K / M) x = a u + b x.
// J = 1/2 int (u^2 + (a u + b x)^2) dt, free final state: with z = (x, x'), z' = A z + B u,
// running cost 1/2 (z^T Q z + 2 z^T N u + R u^2), the optimum is u = -R^-1 (N^T z + B^T p) and
// [z; p]' = H [z; p],  H = [[A~, -B R^-1 B^T], [-(Q - N R^-1 N^T), -A~^T]],  A~ = A - B R^-1 N^T,
// with z(0) = z0, p(tf) = 0; J* = 1/2 z0^T p(0).
struct ExactLq {
  Eigen::Matrix4d H;
  Eigen::Vector4d w0;  // [z0; p0]
  double a, b, R;
  Eigen::Vector2d N, B;
  double cost;

  ExactLq(double m1, double k1, double m2, double k2, double x0, double v0, double tf) {
    const double M = m1 + m2, K = k1 + k2;
    a = m2 / M;
    b = k2 - m2 * K / M;
    R = 1.0 + a * a;
    Eigen::Matrix2d A, Q;
    A << 0, 1, -K / M, 0;
    B << 0, 1 / M;
    N << a * b, 0;
    Q << b * b, 0, 0, 0;
    const Eigen::Matrix2d At = A - B * N.transpose() / R;
    H << At, -B * B.transpose() / R, -(Q - N * N.transpose() / R), -At.transpose();
    const Eigen::Matrix4d E = (H * tf).exp();
    const Eigen::Vector2d z0(x0, v0);
    const Eigen::Vector2d p0 =
        -E.block<2, 2>(2, 2).partialPivLu().solve(E.block<2, 2>(2, 0) * z0);
    w0 << z0, p0;
    cost = 0.5 * z0.dot(p0);
  }
  double Control(double t) const {
    const Eigen::Vector4d w = (H * t).exp() * w0;
    return -(N.dot(w.head<2>()) + B.dot(w.tail<2>())) / R;
  }
};

TEST(SlidingMasses, ExactLqSolutionReproducesTheCatalogue) {
  const ExactLq lq(0.5, 1.0, 0.5, 10.0, 1.0, 0.0, 1.0);
  EXPECT_NEAR(lq.cost, 4.1308424976, 1e-9);  // docs/catalogue.md §6
  EXPECT_NEAR(lq.Control(0.0), -1.98369, 1e-5);
  EXPECT_NEAR(lq.Control(1.0), 1.43385, 1e-5);
}

class ZeroOptimum : public ::testing::TestWithParam<std::tuple<const char*, Method>> {};

TEST_P(ZeroOptimum, ControlAndTieForceVanish) {
  const auto [id, method] = GetParam();
  const Problem problem = MakeCatalogueProblem(id, ControlKind::kPiecewiseLinear, 100);
  SolverSummary summary;
  Solution solution;
  Solve(Options(method), problem, &summary, &solution);
  std::printf("%s %s: %s\n", id, MethodName(method), summary.BriefReport().c_str());
  ASSERT_TRUE(solution.ok) << solution.message;
  ASSERT_TRUE(summary.IsSolutionUsable());
  const double max_u = solution.coefficients.lpNorm<Eigen::Infinity>();
  const double max_tie = solution.trajectory.lambda.row(kTie).lpNorm<Eigen::Infinity>();
  std::printf("  max|u| = %.3e, max|lambda_tie| = %.3e, J = %.3e\n", max_u, max_tie, solution.cost);
  EXPECT_LT(max_u, kZeroTolerance);
  if (std::string(id) == "SM-1b") {
    EXPECT_LT(max_tie, kZeroTolerance);
  }
}

INSTANTIATE_TEST_SUITE_P(Sm1ab, ZeroOptimum,
                         ::testing::Combine(::testing::Values("SM-1a", "SM-1b"),
                                            ::testing::Values(Method::kLbfgs, Method::kSweep)));

class LinearQuadratic : public ::testing::TestWithParam<Method> {};

TEST_P(LinearQuadratic, Sm1cMatchesTheExactOptimumOverTheWholeHorizon) {
  const Method method = GetParam();
  const Problem problem = MakeCatalogueProblem("SM-1c", ControlKind::kPiecewiseLinear, 100);
  const ExactLq lq(0.5, 1.0, 0.5, 10.0, 1.0, 0.0, 1.0);
  // The defaults, sweep_relaxation = 1 included: omega = 1 overshoots on SM-1c (the L2 Hessian
  // of J in u is ~2, so |1 - omega H| ~ 1 and the plain sweep barely contracts: J 91 -> 73 in
  // 15 iterations, 2.8e-3 off after 200); the adaptive omega (~0.5 from the curvature along
  // the first sweep) and Anderson acceleration converge in 6.
  const SolverOptions options = Options(method);
  SolverSummary summary;
  Solution solution;
  Solve(options, problem, &summary, &solution);
  std::printf("SM-1c %s: %s\n", MethodName(method), summary.BriefReport().c_str());
  ASSERT_TRUE(solution.ok) << solution.message;
  const double cost_error = (solution.cost - lq.cost) / lq.cost;
  double max_error = 0.0, max_error_end = 0.0;
  const auto& t = solution.trajectory.t;
  for (size_t i = 0; i < t.size(); ++i) {
    const double e = std::abs(solution.trajectory.u(0, i) - lq.Control(t[i]));
    max_error = std::max(max_error, e);
    if (t[i] >= 0.95 * problem.tf) max_error_end = std::max(max_error_end, e);
  }
  std::printf("  J = %.10f (exact %.10f, rel. error %.2e), max|u - u*| = %.2e, last 5 %%: %.2e\n",
              solution.cost, lq.cost, cost_error, max_error, max_error_end);
  EXPECT_LT(std::abs(cost_error), kCostTolerance);
  EXPECT_LT(max_error, kControlTolerance);
  EXPECT_LT(max_error_end, kControlTolerance);
}

INSTANTIATE_TEST_SUITE_P(Sm1c, LinearQuadratic,
                         ::testing::Values(Method::kLbfgs, Method::kSweep));

}  // namespace
}  // namespace ocp
