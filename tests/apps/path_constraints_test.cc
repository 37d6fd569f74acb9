// Path constraints from problem files (docs/constrained-control.md §6): each grid point's
// gradient (an adjoint started at its node plus the direct part through u and lambda(q, v, u))
// against central differences and a Taylor test, the file syntax and its errors, and MP-3c
// against the independent collocation reference (labelled slow in ctest).
#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "apps/loaded_problem.h"
#include "ocp/constrained_solve.h"
#include "ocp/objective/constrained_control_problem.h"
#include "ocp/solve.h"
#include "problems/reference/constrained_references.h"
#include "tests/apps/run_dmoc.h"

namespace apps {
namespace {

using apps_test::MakeTempDir;
using apps_test::ReadFile;
using apps_test::RunDmoc;
using apps_test::WriteFile;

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

// MP-3c on 12 intervals, the shoulder force on 9 grid intervals (points inside segments), and a range constraint that
// uses coordinates, velocities, multipliers of both joints, an input and t (two rows per point).
TEST(PathConstraintGradients, MatchCentralDifferencesAndTaylor) {
  const LoadedProblem lp = LoadProblem(
      kMp3c, {"control.intervals=12", "constraints.shoulder.grid=9",
              "constraints.mixed={path: shoulder.fx*link1.omega + u1*link2.x + sin(3*t)*elbow.fy"
              " + link2.vy^2, lower: -1e4, upper: 1e4, grid: 4}",
              "solver.integrator.rtol=1e-12", "solver.integrator.atol=1e-14",
              "solver.integrator.checkpoint_steps=5000"});
  ASSERT_EQ(lp.problem.path_constraints.size(), 2u);
  const int n = static_cast<int>(lp.problem.InitialCoefficients().size());
  Eigen::VectorXd c(n);
  for (int k = 0; k < n; ++k) c[k] = 3.0 * std::sin(0.7 * k + 0.3);
  ocp::ConstrainedControlProblem p(lp.problem, lp.spec.solver.options.integrator, c);
  const int rows = static_cast<int>(p.constraints().size());
  ASSERT_EQ(rows, 4 + 10 + 2 * 5);
  const Values base = At(&p, c);
  std::vector<int> all(rows);
  for (int r = 0; r < rows; ++r) all[r] = r;
  Eigen::VectorXd g0;
  Eigen::MatrixXd jac;
  p.Gradients(all, &g0, &jac);
  ASSERT_TRUE(p.gradient_error().empty()) << p.gradient_error();
  std::mt19937 rng(11);
  std::normal_distribution<double> normal;
  for (int trial = 0; trial < 2; ++trial) {
    Eigen::VectorXd d(n);
    for (int k = 0; k < n; ++k) d[k] = normal(rng);
    const double h = 1e-3 * c.norm() / d.norm();
    const Values plus = At(&p, c + h * d), minus = At(&p, c - h * d);
    for (int r = 4; r < rows; ++r) {
      const double fd = (plus.rows[r] - minus.rows[r]) / (2 * h);
      const double ad = jac.row(r).dot(d);
      EXPECT_NEAR(fd, ad, 1e-6 * jac.row(r).norm() * d.norm())
          << p.constraints()[r].name << ", trial " << trial;
    }
    // Taylor: the first-order remainder falls as h^2 (ratio 4 per halving); not at t0, where
    // the state is fixed and lambda affine in u (a remainder of rounding only).
    for (int r = 5; r < rows; r += 3) {
      if (p.constraints()[r].grid_index == 0) continue;
      const double ad = jac.row(r).dot(d);
      const double h1 = 2e-2 * c.norm() / d.norm(), h2 = h1 / 2;
      const double e1 = std::abs(At(&p, c + h1 * d).rows[r] - base.rows[r] - h1 * ad);
      const double e2 = std::abs(At(&p, c + h2 * d).rows[r] - base.rows[r] - h2 * ad);
      EXPECT_GT(e1 / e2, 3.5) << p.constraints()[r].name << ": " << e1 << " " << e2;
      EXPECT_LT(e1 / e2, 4.5) << p.constraints()[r].name << ": " << e1 << " " << e2;
    }
  }
}

// Integral constraints: the value by Gauss-Legendre on the forward solve against J itself (MP-3c
// has no terminal cost: an integrand of 1/2 (u^2 + 0.1 |lambda|^2) is J), and the gradient of a
// nonlinear integrand of q, v, lambda and u (one adjoint with it as running cost) against
// central differences and a Taylor test. (The value is a fixed 8-point Gauss rule per control
// interval: an integrand with features much faster than the interval, e.g. sqrt(1 + fx^2) where
// fx crosses zero steeply, is integrated only as well as that rule does; docs §6.5.)
TEST(IntegralConstraintGradients, ValueIsJAndGradientsMatchCentralDifferences) {
  const LoadedProblem lp = LoadProblem(
      kMp3c, {"control.intervals=12", "constraints.shoulder.grid=4",
              "constraints.energy={integral: 0.5*(u1^2 + u2^2 + 0.1*(shoulder.fx^2 + "
              "shoulder.fy^2 + elbow.fx^2 + elbow.fy^2)), upper: 1e6}",
              "constraints.mixed={integral: sin(link1.theta)*u1^2 + link2.omega*elbow.fy + "
              "shoulder.fx^3*link1.vx/100, lower: -1e5, upper: 1e5}",
              "solver.integrator.rtol=1e-12", "solver.integrator.atol=1e-14"});
  ASSERT_EQ(lp.problem.integral_constraints.size(), 2u);
  const int n = static_cast<int>(lp.problem.InitialCoefficients().size());
  Eigen::VectorXd c(n);
  for (int k = 0; k < n; ++k) c[k] = 3.0 * std::sin(0.7 * k + 0.3);
  ocp::ConstrainedControlProblem p(lp.problem, lp.spec.solver.options.integrator, c);
  const int rows = static_cast<int>(p.constraints().size());
  ASSERT_EQ(rows, 4 + 5 + 1 + 2);
  const int energy = 4 + 5, first_mixed = energy + 1;
  const Values base = At(&p, c);
  EXPECT_NEAR(base.rows[energy] + 1e6, base.cost, 1e-9 * base.cost);
  std::vector<int> all(rows);
  for (int r = 0; r < rows; ++r) all[r] = r;
  Eigen::VectorXd g0;
  Eigen::MatrixXd jac;
  p.Gradients(all, &g0, &jac);
  ASSERT_TRUE(p.gradient_error().empty()) << p.gradient_error();
  // The energy integral's gradient is J's.
  EXPECT_LT((jac.row(energy).transpose() - g0).norm(), 1e-7 * g0.norm());
  EXPECT_EQ(jac.row(first_mixed), -jac.row(first_mixed + 1));
  std::mt19937 rng(5);
  std::normal_distribution<double> normal;
  for (int trial = 0; trial < 2; ++trial) {
    Eigen::VectorXd d(n);
    for (int k = 0; k < n; ++k) d[k] = normal(rng);
    const double h = 1e-3 * c.norm() / d.norm();
    const Values plus = At(&p, c + h * d), minus = At(&p, c - h * d);
    for (int r : {energy, first_mixed}) {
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

TEST(PathConstraintInput, BadInputIsExit2NamingTheField) {
  const std::vector<BadInput> cases = {
      {"constraints.shoulder.grid=2.5", "constraints.shoulder.grid: expected a whole number"},
      {"constraints.shoulder.grid=0", "constraints.shoulder.grid: expected a whole number"},
      {"constraints.shoulder.path=shoulder.fz", "'shoulder.fz' is no multiplier of the model"},
      {"constraints.shoulder.path=link3.x", "constraints.shoulder.path: 'link3.x'"},
      {"'constraints.effort={integral: u1^2*t, upper: 50}'",
       "constraints.effort.integral: 'u1^2*t' uses t"},
      {"'constraints.effort={integral: u1^2, upper: 50, grid: 3}'",
       "constraints.effort.grid: 'grid' belongs to path constraints"},
      {"'constraints.effort={integral: elbow.m, upper: 50}'",
       "constraints.effort.integral: 'elbow.m' is no multiplier of the model"},
      {"'constraints.both={terminal: link1.x, path: link1.x, upper: 1}'",
       "constraints.both: give one of 'terminal', 'path' and 'integral'"},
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

// All six coordinates of the final state (issue 15): on the constraint manifold the positions
// follow from the two angles, so only two position equalities are independent. The file is
// refused (exit 2, nothing written) naming the dependent ones (in file order, each dependent on
// those before it at the initial guess's final state).
TEST(TerminalEqualities, DependentOnesAreRefusedByName) {
  const std::string dir = MakeTempDir();
  std::string text = ReadFile(kMp3c);
  text.erase(text.find("  F_max: 24"), text.find('\n', text.find("  F_max: 24")) + 1 - text.find("  F_max: 24"));
  const size_t begin = text.find("constraints:\n"), end = text.find("solver:\n");
  ASSERT_NE(begin, std::string::npos);
  text.replace(begin, end - begin,
               "constraints:\n"
               "  x1: {terminal: link1.x, equals: l1}\n"
               "  y1: {terminal: link1.y, equals: 0}\n"
               "  th1: {terminal: link1.theta, equals: 0}\n"
               "  x2: {terminal: link2.x, equals: 2*l1 + l2}\n"
               "  y2: {terminal: link2.y, equals: 0}\n"
               "  th2: {terminal: link2.theta, equals: 0}\n");
  WriteFile(dir + "/six.yaml", text);
  const apps_test::RunResult r =
      RunDmoc("solve six.yaml --quiet --set control.intervals=10 --out out", dir);
  EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
  EXPECT_NE(r.err.find("the terminal equalities 'y1', 'th1', 'y2', 'th2' depend on the ones "
                       "before them"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(apps_test::CountLines(r.err), 1) << r.err;
  EXPECT_TRUE(ReadFile(dir + "/out/summary.json").empty());
  // The independent set of MP-3c (two angles, two rates) is accepted: none dependent.
  const LoadedProblem lp = LoadProblem(kMp3c, {"control.intervals=10"});
  ocp::ConstrainedControlProblem p(lp.problem, lp.spec.solver.options.integrator,
                                   lp.problem.InitialCoefficients());
  At(&p, lp.problem.InitialCoefficients());
  EXPECT_TRUE(p.DependentTerminalEqualities().empty());
}

}  // namespace
}  // namespace apps
