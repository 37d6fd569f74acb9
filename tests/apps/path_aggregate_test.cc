// KS aggregates of path constraints (docs/constrained-control.md §6.3): the aggregate's value
// against its definition from the grid points' values, its gradient (one backward solve with a
// jump at every point, AdjointSolver::SolveFromPoints) against the softmax-weighted sum of the
// points' own gradients (one SolveFrom each), against central differences and a Taylor test;
// the file syntax and its errors.
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "apps/loaded_problem.h"
#include "ocp/objective/constrained_control_problem.h"
#include "tests/apps/run_dmoc.h"

namespace apps {
namespace {

using apps_test::MakeTempDir;
using apps_test::ReadFile;
using apps_test::RunDmoc;

const std::string kMp3c = std::string(DMOC_SOURCE_DIR) + "/problems/mp-3c.yaml";

struct Values {
  double cost = 0.0;
  Eigen::VectorXd rows;
};

Values At(ocp::ConstrainedControlProblem* p, const Eigen::VectorXd& c) {
  Values v;
  std::string why;
  EXPECT_TRUE(p->Evaluate(c, &v.cost, &v.rows, &why)) << why;
  return v;
}

// MP-3c on 12 intervals; the shoulder force on 9 grid intervals (points inside segments and at
// nodes) and a range constraint of coordinates, velocities, multipliers, an input and t on 6,
// the extra overrides making them aggregates.
LoadedProblem Mp3cSmall(const std::vector<std::string>& extra) {
  std::vector<std::string> sets = {
      "control.intervals=12", "constraints.shoulder.grid=9",
      "constraints.mixed={path: shoulder.fx*link1.omega + u1*link2.x + sin(3*t)*elbow.fy"
      " + link2.vy^2, lower: -40, upper: 40, grid: 6}",
      "solver.integrator.rtol=1e-12", "solver.integrator.atol=1e-14",
      "solver.integrator.checkpoint_steps=5000"};
  sets.insert(sets.end(), extra.begin(), extra.end());
  return LoadProblem(kMp3c, sets);
}

Eigen::VectorXd Coefficients(int n) {
  Eigen::VectorXd c(n);
  for (int k = 0; k < n; ++k) c[k] = 3.0 * std::sin(0.7 * k + 0.3);
  return c;
}

std::vector<int> AllRows(const ocp::ConstrainedControlProblem& p) {
  std::vector<int> all(p.constraints().size());
  for (size_t r = 0; r < all.size(); ++r) all[r] = static_cast<int>(r);
  return all;
}

// The aggregate rows against the per-point rows of the same problem without aggregates: the
// value is (1/rho) log sum exp(rho (g_i - bound)) of the points' values, the gradient the
// softmax-weighted sum of the points' gradients (linearity of the adjoint: one backward solve
// with all the jumps against one solve per point).
TEST(PathAggregate, IsTheSoftmaxWeightedSumOfThePointGradients) {
  const double rho_s = 0.4, rho_m = 0.1;
  const LoadedProblem plain = Mp3cSmall({});
  const LoadedProblem agg = Mp3cSmall(
      {"constraints.shoulder.aggregate=ks", "constraints.shoulder.rho=" + std::to_string(rho_s),
       "constraints.shoulder.windows=2", "constraints.mixed.aggregate=ks",
       "constraints.mixed.rho=" + std::to_string(rho_m)});
  const Eigen::VectorXd c = Coefficients(static_cast<int>(plain.problem.InitialCoefficients().size()));
  ocp::ConstrainedControlProblem pp(plain.problem, plain.spec.solver.options.integrator, c);
  ocp::ConstrainedControlProblem pa(agg.problem, agg.spec.solver.options.integrator, c);
  // plain: 4 terminal, 10 shoulder points, 7 mixed points x 2 bounds; aggregated: 4 terminal,
  // shoulder windows of 5 and 5 points, mixed upper and lower.
  ASSERT_EQ(pp.constraints().size(), 4u + 10u + 14u);
  ASSERT_EQ(pa.constraints().size(), 4u + 2u + 2u);
  const Values vp = At(&pp, c), va = At(&pa, c);
  EXPECT_NEAR(vp.cost, va.cost, 1e-12 * vp.cost);
  Eigen::VectorXd gp, ga;
  Eigen::MatrixXd jp, ja;
  pp.Gradients(AllRows(pp), &gp, &jp);
  ASSERT_TRUE(pp.gradient_error().empty()) << pp.gradient_error();
  pa.Gradients(AllRows(pa), &ga, &ja);
  ASSERT_TRUE(pa.gradient_error().empty()) << pa.gradient_error();
  EXPECT_LT((ga - gp).norm(), 1e-12 * gp.norm());
  // Per aggregate row: its points' rows in the plain problem (upper rows: g - F; lower rows:
  // lower - g), its rho.
  struct Expected {
    int row;
    std::vector<int> point_rows;
    double rho;
  };
  std::vector<Expected> expected = {{4, {4, 5, 6, 7, 8}, rho_s}, {5, {9, 10, 11, 12, 13}, rho_s}};
  Expected upper{6, {}, rho_m}, lower{7, {}, rho_m};
  for (int i = 0; i < 7; ++i) {
    upper.point_rows.push_back(14 + 2 * i);
    lower.point_rows.push_back(15 + 2 * i);
  }
  expected.push_back(upper);
  expected.push_back(lower);
  for (const Expected& e : expected) {
    double m = -INFINITY, sum = 0.0;
    for (int r : e.point_rows) m = std::max(m, vp.rows[r]);
    Eigen::VectorXd w(e.point_rows.size());
    for (size_t i = 0; i < e.point_rows.size(); ++i) sum += w[i] = std::exp(e.rho * (vp.rows[e.point_rows[i]] - m));
    w /= sum;
    const double ks = m + std::log(sum) / e.rho;
    EXPECT_NEAR(va.rows[e.row], ks, 1e-10 * std::max(1.0, std::abs(ks))) << pa.constraints()[e.row].name;
    EXPECT_GE(va.rows[e.row], m);
    EXPECT_LE(va.rows[e.row], m + std::log(double(e.point_rows.size())) / e.rho + 1e-12);
    Eigen::VectorXd weighted = Eigen::VectorXd::Zero(c.size());
    for (size_t i = 0; i < e.point_rows.size(); ++i)
      weighted += w[i] * jp.row(e.point_rows[i]).transpose();
    // The lower rows of the plain problem are lower - g, the aggregate's row lower - smooth min:
    // both carry the sign -1, so the weighted sum compares directly.
    EXPECT_LT((ja.row(e.row).transpose() - weighted).norm(), 1e-8 * weighted.norm())
        << pa.constraints()[e.row].name << ": " << (ja.row(e.row).transpose() - weighted).norm()
        << " of " << weighted.norm();
  }
}

// MP-3c's own structure (the file's tolerances, a grid of nodes and midpoints: two points per
// forward segment) on 40 intervals, at a strongly peaked and a spread weighting: the aggregate's
// one backward solve against the 81 point solves, weighted.
TEST(PathAggregate, MatchesThePointGradientsOnMp3csGrid) {
  for (const char* rho : {"1", "100"}) {
    const std::vector<std::string> grid = {"control.intervals=40", "constraints.shoulder.grid=80"};
    std::vector<std::string> sets = grid;
    sets.push_back("constraints.shoulder.aggregate=ks");
    sets.push_back(std::string("constraints.shoulder.rho=") + rho);
    const LoadedProblem plain = LoadProblem(kMp3c, grid), agg = LoadProblem(kMp3c, sets);
    const Eigen::VectorXd c =
        Coefficients(static_cast<int>(plain.problem.InitialCoefficients().size()));
    ocp::ConstrainedControlProblem pp(plain.problem, plain.spec.solver.options.integrator, c);
    ocp::ConstrainedControlProblem pa(agg.problem, agg.spec.solver.options.integrator, c);
    ASSERT_EQ(pp.constraints().size(), 4u + 81u);
    ASSERT_EQ(pa.constraints().size(), 4u + 1u);
    const Values vp = At(&pp, c);
    At(&pa, c);
    Eigen::VectorXd gp, ga;
    Eigen::MatrixXd jp, ja;
    pp.Gradients(AllRows(pp), &gp, &jp);
    ASSERT_TRUE(pp.gradient_error().empty()) << pp.gradient_error();
    pa.Gradients({4}, &ga, &ja);
    ASSERT_TRUE(pa.gradient_error().empty()) << pa.gradient_error();
    const Eigen::VectorXd x = vp.rows.segment(4, 81);
    const Eigen::VectorXd w = (std::stod(rho) * (x.array() - x.maxCoeff())).exp().matrix();
    const Eigen::VectorXd weighted = jp.middleRows(4, 81).transpose() * (w / w.sum());
    EXPECT_LT((ja.row(0).transpose() - weighted).norm(), 1e-6 * weighted.norm())
        << "rho " << rho << ": " << (ja.row(0).transpose() - weighted).norm() << " of "
        << weighted.norm();
  }
}

// The aggregate rows against central differences of their values along random directions, and
// the Taylor remainder's ratio 4 per halving.
TEST(PathAggregate, GradientsMatchCentralDifferencesAndTaylor) {
  const LoadedProblem lp = Mp3cSmall(
      {"constraints.shoulder.aggregate=ks", "constraints.shoulder.rho=0.4",
       "constraints.shoulder.windows=3", "constraints.mixed.aggregate=ks",
       "constraints.mixed.rho=0.1"});
  const Eigen::VectorXd c = Coefficients(static_cast<int>(lp.problem.InitialCoefficients().size()));
  ocp::ConstrainedControlProblem p(lp.problem, lp.spec.solver.options.integrator, c);
  const int rows = static_cast<int>(p.constraints().size());
  ASSERT_EQ(rows, 4 + 3 + 2);
  const Values base = At(&p, c);
  Eigen::VectorXd g0;
  Eigen::MatrixXd jac;
  p.Gradients(AllRows(p), &g0, &jac);
  ASSERT_TRUE(p.gradient_error().empty()) << p.gradient_error();
  std::mt19937 rng(7);
  std::normal_distribution<double> normal;
  for (int trial = 0; trial < 2; ++trial) {
    Eigen::VectorXd d(c.size());
    for (int k = 0; k < d.size(); ++k) d[k] = normal(rng);
    const double h = 1e-3 * c.norm() / d.norm();
    const Values plus = At(&p, c + h * d), minus = At(&p, c - h * d);
    for (int r = 4; r < rows; ++r) {
      const double fd = (plus.rows[r] - minus.rows[r]) / (2 * h);
      const double ad = jac.row(r).dot(d);
      EXPECT_NEAR(fd, ad, 1e-6 * jac.row(r).norm() * d.norm())
          << p.constraints()[r].name << ", trial " << trial;
      const double h1 = 1e-2 * c.norm() / d.norm(), h2 = h1 / 2;
      const double e1 = std::abs(At(&p, c + h1 * d).rows[r] - base.rows[r] - h1 * ad);
      const double e2 = std::abs(At(&p, c + h2 * d).rows[r] - base.rows[r] - h2 * ad);
      EXPECT_GT(e1 / e2, 3.5) << p.constraints()[r].name << ": " << e1 << " " << e2;
      EXPECT_LT(e1 / e2, 4.5) << p.constraints()[r].name << ": " << e1 << " " << e2;
    }
  }
}

struct BadInput {
  std::string set;
  std::string expected;  // in the one-line message
};

TEST(PathAggregateInput, BadInputIsExit2NamingTheField) {
  const std::string s = "constraints.shoulder.";
  const std::vector<BadInput> cases = {
      {s + "aggregate=max", s + "aggregate: unknown aggregate 'max'"},
      {s + "aggregate=ks", s + "aggregate: 'aggregate: ks' needs 'rho: <number > 0>'"},
      {s + "aggregate=ks --set " + s + "rho=0", s + "rho: expected a finite rho > 0"},
      {s + "aggregate=ks --set " + s + "rho=-3", s + "rho: expected a finite rho > 0"},
      {s + "aggregate=ks --set " + s + "rho=10 --set " + s + "windows=242",
       s + "windows: expected a whole number of windows between 1 and the grid's points"},
      {s + "aggregate=ks --set " + s + "rho=10 --set " + s + "windows=1.5",
       s + "windows: expected a whole number"},
      {s + "rho=10", s + "rho: 'rho' belongs to 'aggregate: ks'"},
      {s + "windows=3", s + "windows: 'windows' belongs to 'aggregate: ks'"},
      {"'constraints.eq={path: link1.x, equals: 0.2, aggregate: ks, rho: 10}'",
       "constraints.eq.aggregate: an equality cannot be aggregated"},
      {"'constraints.theta1_end={terminal: link1.theta, equals: 0, aggregate: ks}'",
       "constraints.theta1_end.aggregate: 'aggregate' belongs to path constraints"},
      {s + "aggregate=ks --set " + s + "rho=10 --set 'horizon={t0: 0, tf: free, start: 1, "
           "lower: 0.5, upper: 2}'",
       s + "aggregate: KS aggregates are not implemented together with a free final time"},
  };
  for (const BadInput& c : cases) {
    const std::string dir = MakeTempDir();
    const apps_test::RunResult r =
        RunDmoc("solve problems/mp-3c.yaml --quiet --set " + c.set + " --out '" + dir + "/out'");
    EXPECT_EQ(r.exit_code, 2) << c.set << "\n" << r.err;
    EXPECT_NE(r.err.find(c.expected), std::string::npos) << c.set << "\n" << r.err;
    EXPECT_EQ(apps_test::CountLines(r.err), 1) << r.err;
    EXPECT_TRUE(ReadFile(dir + "/out/summary.json").empty());
  }
}

}  // namespace
}  // namespace apps
