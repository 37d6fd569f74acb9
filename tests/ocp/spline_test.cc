// The uniform cubic B-spline control (ControlKind::kCubicSpline): the basis (partition of unity,
// C2 at the nodes, Gram matrix, interpolation, bounds), the mesh-continuation prolongation, the
// adjoint gradient against finite differences, and the accuracy of the solved PD-2b and MP-3b
// against the minimal-coordinate references over the whole horizon.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "testing/catalogue_problems.h"
#include "ocp/problem/control_parameterization.h"
#include "ocp/objective/gradient_check.h"
#include "ocp/objective/ocp_objective.h"
#include "ocp/solve.h"
#include "problems/reference/solve_reference.h"
#include "tests/ocp/random_vector.h"
#include "tests/ocp/smooth_control.h"

namespace ocp {
namespace {

constexpr ControlKind kSpline = ControlKind::kCubicSpline;

using ocp_test::RandomVector;

// ---- basis ------------------------------------------------------------------------------------

TEST(SplineBasis, SizesPartitionOfUnityAndContinuityFlags) {
  const ControlParameterization p(kSpline, 2, 0.5, 2.0, 7);
  EXPECT_EQ(p.num_basis(), 10);
  EXPECT_EQ(p.num_parameters(), 20);
  EXPECT_EQ(p.num_active(), 4);
  EXPECT_EQ(p.first_basis(3), 3);
  std::mt19937 gen(3);
  std::uniform_real_distribution<double> d(0.5, 2.0);
  for (int i = 0; i < 200; ++i) {
    const double t = i < 8 ? p.nodes()[std::min(i, 7)] : d(gen);
    const int k = p.IntervalOf(t);
    double b[kMaxActiveBasis], db[kMaxActiveBasis];
    p.BasisValues(t, k, b);
    p.BasisDerivatives(t, k, db);
    double sum = 0.0, dsum = 0.0;
    for (int a = 0; a < 4; ++a) {
      EXPECT_GE(b[a], 0.0);
      sum += b[a];
      dsum += db[a];
    }
    EXPECT_NEAR(sum, 1.0, 1e-15);
    EXPECT_NEAR(dsum, 0.0, 1e-13);
  }
  // Constant: all coefficients equal, u constant, u' = 0.
  const Eigen::VectorXd c = p.Constant(Eigen::Vector2d(1.5, -2.0));
  Eigen::VectorXd u, ud;
  p.Eval(c, 1.234, p.IntervalOf(1.234), &u, &ud);
  EXPECT_NEAR(u[0], 1.5, 1e-15);
  EXPECT_NEAR(u[1], -2.0, 1e-15);
  EXPECT_NEAR(ud.lpNorm<Eigen::Infinity>(), 0.0, 1e-13);
  const ParameterizedControl control(p, c);
  for (int i = 0; i < 6; ++i) EXPECT_TRUE(control.IsContinuousAt(i));
}

// u, u' and u'' from the left (interval k - 1 at its right end) and from the right (interval k)
// agree at every interior node. u'' from Eval's u' (a quadratic on the interval) by the
// one-sided three-point rule, exact for quadratics.
TEST(SplineBasis, IsTwiceContinuouslyDifferentiableAtTheNodes) {
  const int n = 9;
  const ControlParameterization p(kSpline, 1, 0.0, 3.0, n);
  const double h = p.step();
  const Eigen::VectorXd c = 5.0 * RandomVector(p.num_parameters(), 4);
  const double scale = c.cwiseAbs().maxCoeff();
  auto eval = [&](int k, double t, double* u, double* ud) {
    Eigen::VectorXd uu, uud;
    p.Eval(c, t, k, &uu, &uud);
    *u = uu[0];
    *ud = uud[0];
  };
  double max_jump3 = 0.0;
  for (int k = 1; k < n; ++k) {
    const double tk = p.nodes()[k], dl = h / 4;
    double ul, udl, ur, udr, u1, ud1, u2, ud2;
    eval(k - 1, tk, &ul, &udl);
    eval(k, tk, &ur, &udr);
    EXPECT_NEAR(ul, ur, 1e-12 * scale) << "node " << k;
    EXPECT_NEAR(udl, udr, 1e-12 * scale / h) << "node " << k;
    eval(k - 1, tk - dl, &u1, &ud1);
    eval(k - 1, tk - 2 * dl, &u2, &ud2);
    const double uddl = (3 * udl - 4 * ud1 + ud2) / (2 * dl);
    const double u3l = (udl - 2 * ud1 + ud2) / (dl * dl);  // u''' on interval k - 1
    eval(k, tk + dl, &u1, &ud1);
    eval(k, tk + 2 * dl, &u2, &ud2);
    const double uddr = (-3 * udr + 4 * ud1 - ud2) / (2 * dl);
    const double u3r = (udr - 2 * ud1 + ud2) / (dl * dl);
    EXPECT_NEAR(uddl, uddr, 1e-12 * scale / (h * h)) << "node " << k;
    max_jump3 = std::max(max_jump3, std::abs(u3l - u3r));
  }
  // Not C3: the third derivative does jump (the check above is not vacuous).
  EXPECT_GT(max_jump3, 1e-2 * scale / (h * h * h));
}

// G against 6-point Gauss-Legendre on every interval (exact for the degree-6 products; the
// implementation uses its own 4-point element matrix), entry by entry; 7 diagonals.
TEST(SplineBasis, GramMatrixMatchesQuadratureAndIsBanded) {
  const ControlParameterization p(kSpline, 1, -0.3, 1.7, 6);
  const int n = p.num_basis();
  const double x[6] = {-0.9324695142031521, -0.6612093864662645, -0.2386191860831969,
                       0.2386191860831969,  0.6612093864662645,  0.9324695142031521};
  const double w[6] = {0.1713244923791704, 0.3607615730481386, 0.4679139345726910,
                       0.4679139345726910, 0.3607615730481386, 0.1713244923791704};
  Eigen::MatrixXd g_quad = Eigen::MatrixXd::Zero(n, n), g = Eigen::MatrixXd::Zero(n, n);
  for (int k = 0; k < p.intervals(); ++k) {
    const double a = p.nodes()[k], b = p.nodes()[k + 1];
    for (int i = 0; i < 6; ++i) {
      const double t = 0.5 * (a + b) + 0.5 * (b - a) * x[i];
      double phi[kMaxActiveBasis];
      p.BasisValues(t, k, phi);
      for (int r = 0; r < 4; ++r)
        for (int s = 0; s < 4; ++s) g_quad(k + r, k + s) += 0.5 * (b - a) * w[i] * phi[r] * phi[s];
    }
  }
  for (int l = 0; l < n; ++l) g.col(l) = p.ApplyGram(Eigen::VectorXd::Unit(n, l));
  EXPECT_LT((g - g_quad).cwiseAbs().maxCoeff(), 1e-12 * g_quad.cwiseAbs().maxCoeff());
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      if (std::abs(i - j) > 3) {
        EXPECT_EQ(g(i, j), 0.0);
      }
  EXPECT_GT(std::abs(g(0, 3)), 0.0);
  // Interior entries, the classical values h (2416, 1191, 120, 1) / 5040.
  const double h = p.step();
  EXPECT_NEAR(g(4, 4), h * 2416.0 / 5040.0, 1e-14);
  EXPECT_NEAR(g(4, 5), h * 1191.0 / 5040.0, 1e-14);
  EXPECT_NEAR(g(4, 6), h * 120.0 / 5040.0, 1e-14);
  EXPECT_NEAR(g(4, 7), h * 1.0 / 5040.0, 1e-14);
}

TEST(SplineBasis, InverseGramUndoesGram) {
  for (int n : {1, 2, 7, 300}) {
    const ControlParameterization p(kSpline, 2, 0.0, 4.0, n);
    const Eigen::VectorXd c = RandomVector(p.num_parameters(), n);
    EXPECT_LT((p.ApplyInverseGram(p.ApplyGram(c)) - c).lpNorm<Eigen::Infinity>(), 1e-12)
        << "N = " << n;
    EXPECT_LT((p.ApplyGram(p.ApplyInverseGram(c)) - c).lpNorm<Eigen::Infinity>(), 1e-12)
        << "N = " << n;
  }
}

// Interpolation reproduces every cubic (and so every function of the spline space) exactly.
TEST(SplineBasis, InterpolationReproducesCubics) {
  for (int n : {1, 2, 5, 40}) {
    const ControlParameterization p(kSpline, 2, 0.5, 2.5, n);
    auto f = [](double t) {
      return Eigen::Vector2d(1.0 + 2.0 * t - 3.0 * t * t + 0.5 * t * t * t,
                             -4.0 + t * t * t);
    };
    auto df = [](double t) { return Eigen::Vector2d(2.0 - 6.0 * t + 1.5 * t * t, 3.0 * t * t); };
    const Eigen::VectorXd c = p.Interpolate([&](double t) { return Eigen::VectorXd(f(t)); });
    double err = 0.0, derr = 0.0;
    for (int i = 0; i <= 1000; ++i) {
      const double t = 0.5 + 2.0 * i / 1000.0;
      Eigen::VectorXd u, ud;
      p.Eval(c, t, p.IntervalOf(t), &u, &ud);
      err = std::max(err, (u - f(t)).lpNorm<Eigen::Infinity>());
      derr = std::max(derr, (ud - df(t)).lpNorm<Eigen::Infinity>());
    }
    EXPECT_LT(err, 1e-12) << "N = " << n;
    EXPECT_LT(derr, 1e-11) << "N = " << n;
  }
}

// Convex hull: coefficients in [lo, hi] give u(t) in [lo, hi] (bounds are per coefficient).
TEST(SplineBasis, CoefficientBoundsBoundTheControl) {
  const ControlParameterization p(kSpline, 2, 0.0, 1.0, 8);
  const Eigen::VectorXd lo = p.ExpandBounds(Eigen::Vector2d(-1, -2), -INFINITY);
  const Eigen::VectorXd hi = p.ExpandBounds(Eigen::Vector2d(3, 0.5), INFINITY);
  ASSERT_EQ(lo.size(), p.num_parameters());
  for (int k = 0; k < p.num_basis(); ++k) {
    EXPECT_EQ(lo[p.index(k, 0)], -1);
    EXPECT_EQ(hi[p.index(k, 1)], 0.5);
  }
  // Random coefficients at the bounds (the extreme case) stay inside.
  const Eigen::VectorXd r = RandomVector(p.num_parameters(), 9);
  Eigen::VectorXd c(p.num_parameters());
  for (int i = 0; i < c.size(); ++i) c[i] = r[i] > 0 ? hi[i] : lo[i];
  std::vector<double> t(2001);
  for (int i = 0; i <= 2000; ++i) t[i] = i / 2000.0;
  const Eigen::MatrixXd u = p.Sample(c, t);
  EXPECT_GE(u.row(0).minCoeff(), -1.0 - 1e-15);
  EXPECT_LE(u.row(0).maxCoeff(), 3.0 + 1e-15);
  EXPECT_GE(u.row(1).minCoeff(), -2.0 - 1e-15);
  EXPECT_LE(u.row(1).maxCoeff(), 0.5 + 1e-15);
}

// ---- mesh continuation: nested grids ---------------------------------------------------------

// A spline on 10 intervals is a spline on 30: ProlongCoefficients (solve.h) reproduces it, and
// ProlongPairs keeps s^T y (P^T G_30 P = G_10).
TEST(SplineProlongation, IsExactOnNestedGrids) {
  const Problem coarse = MakeCatalogueProblem("MP-3b", kSpline, 10);
  const Problem fine = MakeCatalogueProblem("MP-3b", kSpline, 30);
  const ControlParameterization pc = coarse.MakeParameterization();
  const ControlParameterization pf = fine.MakeParameterization();
  const Eigen::VectorXd c = RandomVector(pc.num_parameters(), 11);
  const Eigen::VectorXd cf = ProlongCoefficients(coarse, c, fine);
  ASSERT_EQ(cf.size(), pf.num_parameters());
  std::vector<double> t(1201);
  for (int i = 0; i <= 1200; ++i) t[i] = coarse.t0 + (coarse.tf - coarse.t0) * i / 1200.0;
  EXPECT_LT((pc.Sample(c, t) - pf.Sample(cf, t)).cwiseAbs().maxCoeff(), 1e-13);
  // And back (restriction of a spline of the coarse space is exact too).
  EXPECT_LT((ProlongCoefficients(fine, cf, coarse) - c).lpNorm<Eigen::Infinity>(), 1e-12);
  LbfgsPairs pairs;
  pairs.s.push_back(c);
  pairs.y.push_back(RandomVector(pc.num_parameters(), 12));
  const LbfgsPairs out = ProlongPairs(coarse, pairs, fine);
  EXPECT_NEAR(out.s[0].dot(out.y[0]), c.dot(pairs.y[0]), 1e-12 * c.norm() * pairs.y[0].norm());
}

// ---- gradient ---------------------------------------------------------------------------------

// As gradient_test.cc: N = 10, rtol 1e-11, a smooth non-optimal control; central differences
// (Richardson) to 1e-6 of max |g| and the Taylor remainder slope 2; with a restart at every node
// (PD-2b) and with merged segments (the spline is continuous at every node: no adjoint
// re-projection, IDAS steps across the nodes). MP-3b with restarts: measured 1.7e-7, slope 1.99.
TEST(SplineGradient, MatchesFiniteDifferencesAndTaylorSlopeIsTwo) {
  struct Case {
    const char* id;
    double a, b, fd_step, direction;
    bool restarts;
  };
  for (const Case& cs : {Case{"PD-2b", 20.0, 10.0, 5e-3, 10.0, true},
                         Case{"PD-2b", 20.0, 10.0, 5e-3, 10.0, false},
                         Case{"MP-3b", 0.5, 2.0, 3e-2, 2.0, false}}) {
    const Problem problem = MakeCatalogueProblem(cs.id, kSpline, 10);
    dae::IntegratorOptions integrator;
    integrator.rtol = 1e-11;
    integrator.atol = 1e-13;
    integrator.restart_at_continuous_breakpoints = cs.restarts;
    OcpObjective obj(problem, integrator);
    const auto& p = obj.parameterization();
    const Eigen::VectorXd c = p.Interpolate([&](double t) {
      Eigen::VectorXd u(p.nu());
      for (int j = 0; j < p.nu(); ++j) u[j] = cs.a * (1 + j) + cs.b * std::sin(3.0 * t + j);
      return u;
    });
    GradientCheckOptions o;
    o.fd_step = cs.fd_step;
    o.direction_scale = cs.direction;
    o.taylor_steps = {1.0, 0.3, 0.1, 0.03, 0.01, 0.003, 0.001};
    const GradientCheckReport r = CheckGradient(&obj, c, o);
    std::printf("%s cubic_spline %s\n%s", cs.id, cs.restarts ? "restarts" : "merged",
                r.log.c_str());
    ASSERT_TRUE(r.ok) << r.error;
    EXPECT_LT(r.max_relative_error, 1e-6) << cs.id << (cs.restarts ? " restarts" : " merged");
    EXPECT_NEAR(r.taylor_slope, 2.0, 0.2) << cs.id << (cs.restarts ? " restarts" : " merged");
  }
}

// Index 3 (a_lambda from the acceleration-level condition) against the GGL adjoint gradient at
// rtol 1e-11 (itself within 1.7e-7 of the finite differences, test above),
// with a restart at every node and with merged segments: the adjoint's a_q jumps where lambda'
// does, i.e. where du/dt jumps, which the C2 spline never does, so AdjointSolver accepts merged
// segments at index 3 for it (not for PWL/PWC). Measured against the GGL differences: PD-2b
// 3.6e-7 / 6.9e-7, MP-3b 1.2e-6 / 1.2e-6 (the index-3 forward accuracy; gradient_test.cc: 5e-6).
TEST(SplineGradient, IndexThreeWithMergedSegmentsAgreesWithGgl) {
  for (const char* id : {"PD-2b", "MP-3b"}) {
    const bool pd = id[0] == 'P';
    const double a = pd ? 20.0 : 0.5, b = pd ? 10.0 : 2.0;
    const Problem problem = MakeCatalogueProblem(id, kSpline, 10);
    auto control = [&](const OcpObjective& obj) { return ocp_test::SmoothControl(obj, a, b); };
    dae::IntegratorOptions ggl_options;
    ggl_options.rtol = 1e-11;
    ggl_options.atol = 1e-13;
    OcpObjective ggl(problem, ggl_options);
    double j_ggl = 0;
    Eigen::VectorXd g_ggl;
    std::string ggl_error;
    ASSERT_TRUE(ggl.Evaluate(control(ggl), &j_ggl, &g_ggl, &ggl_error)) << ggl_error;
    for (bool restarts : {true, false}) {
      dae::IntegratorOptions o;
      o.formulation = dae::Formulation::kIndex3;
      o.rtol = 1e-10;
      o.atol = 1e-12;
      o.restart_at_continuous_breakpoints = restarts;
      OcpObjective obj(problem, o);
      double j = 0;
      Eigen::VectorXd g;
      std::string error;
      ASSERT_TRUE(obj.Evaluate(control(obj), &j, &g, &error)) << error;
      const double e = (g - g_ggl).lpNorm<Eigen::Infinity>() / g_ggl.lpNorm<Eigen::Infinity>();
      std::printf("%s cubic_spline index 3, %s: gradient error %.2e\n", id,
                  restarts ? "restarts" : "merged", e);
      EXPECT_LT(e, 5e-6) << id << (restarts ? " restarts" : " merged");
    }
  }
}

// ---- accuracy against the minimal-coordinate references ---------------------------------------

// A fine grid over the whole horizon (the last 5 % included) for the reference output.
std::vector<double> FineGrid(const Problem& problem, int points) {
  std::vector<double> t(points + 1);
  for (int i = 0; i <= points; ++i) t[i] = problem.t0 + (problem.tf - problem.t0) * i / points;
  t.back() = problem.tf;
  return t;
}

struct Accuracy {
  double cost_error = 0.0;       // (J - J_ref) / J_ref
  double control_error = 0.0;    // max |u - u_ref| / max |u_ref| on the fine grid
  double tail_error = 0.0;       // the same, over the last 5 % of the horizon only
  int iterations = 0;
  double seconds = 0.0;
};

Accuracy Measure(const char* id, ControlKind kind, int n, double rtol, double gtol = 1e-8,
                 bool restarts = true) {
  const Problem problem = MakeCatalogueProblem(id, kind, n);
  problems::ReferenceOptions ro;
  ro.output_times = FineGrid(problem, 2000);
  static std::map<std::string, problems::ReferenceSolution> refs;
  if (!refs.count(id)) refs[id] = problems::SolveReference(problems::ReferenceProblem::Catalogue(id), ro);
  const problems::ReferenceSolution& ref = refs[id];
  EXPECT_EQ(ref.status, problems::ReferenceStatus::kConverged) << ref.message;
  SolverOptions options;
  options.method = Method::kLbfgs;
  options.integrator.rtol = rtol;
  options.integrator.atol = rtol * 1e-2;
  options.gradient_tolerance = gtol;
  options.integrator.restart_at_continuous_breakpoints = restarts;
  SolverSummary summary;
  Solution solution;
  const auto start = std::chrono::steady_clock::now();
  Solve(options, problem, &summary, &solution);
  Accuracy a;
  a.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_TRUE(solution.ok) << solution.message;
  a.iterations = static_cast<int>(summary.iterations.size()) - 1;
  a.cost_error = (solution.cost - ref.J) / ref.J;
  const Eigen::MatrixXd u = problem.MakeParameterization().Sample(solution.coefficients, ref.t);
  const Eigen::MatrixXd e = (u - ref.u).cwiseAbs();
  const double umax = ref.u.cwiseAbs().maxCoeff();
  a.control_error = e.maxCoeff() / umax;
  const int tail = static_cast<int>(0.95 * (ref.t.size() - 1));
  a.tail_error = e.rightCols(ref.t.size() - tail).maxCoeff() / umax;
  std::printf("%s %s N = %d rtol %.0e: (J - J_ref)/J_ref = %.2e, max|u - u_ref|/max|u_ref| = "
              "%.2e (last 5 %%: %.2e), %d iterations, %.2f s\n  %s\n",
              id, ControlKindName(kind), n, rtol, a.cost_error, a.control_error, a.tail_error,
              a.iterations, a.seconds, summary.BriefReport().c_str());
  return a;
}

// PD-2b at N = 100, rtol 1e-9 (measured: J 2.3e-9, u 6.1e-8 of max |u|, the last 5 % 2.0e-8;
// piecewise linear at the same N and rtol: J 1.8e-9, u 9.1e-5, largest at tf). Already N = 20
// meets 1e-6 in u (measured 4.8e-7).
TEST(SplineAccuracy, Pd2bMatchesTheReferenceWhereLinearDoesNot) {
  const Accuracy a = Measure("PD-2b", kSpline, 100, 1e-9);
  EXPECT_LT(std::abs(a.cost_error), 1e-8);
  EXPECT_LT(a.control_error, 2e-7);
  EXPECT_LT(a.tail_error, 1e-7);
  // Merged segments (IDAS steps across the C2 nodes): the same accuracy (measured u 5.7e-8,
  // J 8.9e-10) in 0.03 s instead of 0.2 s.
  const Accuracy merged = Measure("PD-2b", kSpline, 100, 1e-9, 1e-8, false);
  EXPECT_LT(std::abs(merged.cost_error), 1e-8);
  EXPECT_LT(merged.control_error, 2e-7);
  const Accuracy coarse = Measure("PD-2b", kSpline, 20, 1e-9);
  EXPECT_LT(std::abs(coarse.cost_error), 1e-8);
  EXPECT_LT(coarse.control_error, 1e-6);
  const Accuracy linear = Measure("PD-2b", ControlKind::kPiecewiseLinear, 100, 1e-9);
  EXPECT_LT(std::abs(linear.cost_error), 1e-8);
  EXPECT_GT(linear.control_error, 3e-5);  // the O(h^2) of the linear control
}

// MP-3b: the spline's error is O(h^4) (N = 20, 40, 100, 200 at rtol 1e-9: 1.1e-3, 5.9e-5,
// 1.09e-6, 1.7e-7; 6.6e-8 at N = 200, rtol 1e-10) and largest on [0.9, 1] where u turns fast
// (|u_ref| 5.8 -> 9.0). At N = 100 it is 1.09e-6 whatever rtol (1e-10: 1.10e-6) or gradient
// tolerance (1e-10: 1.12e-6), so the discretisation: N = 120 is the smallest multiple of 10
// (mesh continuation from 10 intervals) that meets 1e-6 (measured 5.2e-7, J 4.5e-9).
// Piecewise linear at N = 100: u 6.1e-4. With merged segments L-BFGS ends in NO_PROGRESS
// (J noise ~1e-9 relative) at the same accuracy (N = 100: u 1.14e-6, J 2.7e-10) in 3.5 s
// instead of 2.0 s, so the test keeps the restarts.
TEST(SplineAccuracy, Mp3bMatchesTheReferenceAtN120) {
  const Accuracy a = Measure("MP-3b", kSpline, 120, 1e-9);
  EXPECT_LT(std::abs(a.cost_error), 1e-8);
  EXPECT_LT(a.control_error, 1e-6);
}

}  // namespace
}  // namespace ocp
