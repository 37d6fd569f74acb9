// Constrained optimal control from problem files (docs/constrained-control.md): the constraint
// functionals' adjoint gradients against central differences and a Taylor test, PD-2c solved
// with its terminal equalities to 1e-8 at a KKT point, the outputs (summary.json constraints,
// trajectory.csv columns), an infeasible file (INFEASIBLE, exit 1, outputs written) and bad
// constraint input (exit 2 naming the field).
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

const std::string kPd2c = std::string(DMOC_SOURCE_DIR) + "/problems/pd-2c.yaml";

// PD-2c with one more, nonlinear range constraint (two rows sharing one adjoint solve).
std::string Pd2cWithRange(const std::string& dir) {
  std::string text = ReadFile(kPd2c);
  const std::string anchor = "  omega_end: {terminal: rod.omega, equals: 0}\n";
  const size_t at = text.find(anchor);
  EXPECT_NE(at, std::string::npos);
  text.insert(at + anchor.size(),
              "  mixed: {terminal: 'rod.x*rod.omega + l*sin(rod.theta)^2 + rod.vy', lower: -50, "
              "upper: 50}\n");
  const std::string file = dir + "/pd-2c-range.yaml";
  WriteFile(file, text);
  return file;
}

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

TEST(ConstraintGradients, MatchCentralDifferencesAndTaylor) {
  const std::string dir = MakeTempDir();
  const LoadedProblem lp = LoadProblem(
      Pd2cWithRange(dir), {"control.intervals=10", "solver.integrator.rtol=1e-12",
                           "solver.integrator.atol=1e-14"});
  const int n = static_cast<int>(lp.problem.InitialCoefficients().size());
  Eigen::VectorXd c(n);
  for (int k = 0; k < n; ++k) c[k] = 20.0 * std::sin(0.7 * k + 0.3);
  ocp::ConstrainedControlProblem p(lp.problem, lp.spec.solver.options.integrator, c);
  ASSERT_EQ(p.constraints().size(), 4u);  // two equalities, the range's two rows
  const Values base = At(&p, c);
  std::vector<int> all{0, 1, 2, 3};
  Eigen::VectorXd g0;
  Eigen::MatrixXd jac;
  p.Gradients(all, &g0, &jac);
  ASSERT_TRUE(p.gradient_error().empty()) << p.gradient_error();
  EXPECT_EQ(jac.row(2), -jac.row(3));  // the range's rows: +-grad g
  std::mt19937 rng(7);
  std::normal_distribution<double> normal;
  for (int trial = 0; trial < 3; ++trial) {
    Eigen::VectorXd d(n);
    for (int k = 0; k < n; ++k) d[k] = normal(rng);
    const double h = 1e-3 * c.norm() / d.norm();
    const Values plus = At(&p, c + h * d), minus = At(&p, c - h * d);
    const double fd_cost = (plus.cost - minus.cost) / (2 * h);
    EXPECT_NEAR(fd_cost, g0.dot(d), 1e-6 * g0.norm() * d.norm()) << "cost, trial " << trial;
    for (int r = 0; r < 3; ++r) {
      const double fd = (plus.rows[r] - minus.rows[r]) / (2 * h);
      const double ad = jac.row(r).dot(d);
      EXPECT_NEAR(fd, ad, 1e-6 * jac.row(r).norm() * d.norm())
          << p.constraints()[r].name << ", trial " << trial;
    }
    // Taylor: the remainder of the first-order model falls as h^2 (ratio 4 per halving).
    for (int r = 0; r < 3; ++r) {
      const double ad = jac.row(r).dot(d);
      const double h1 = 1e-2 * c.norm() / d.norm(), h2 = h1 / 2;
      const double e1 = std::abs(At(&p, c + h1 * d).rows[r] - base.rows[r] - h1 * ad);
      const double e2 = std::abs(At(&p, c + h2 * d).rows[r] - base.rows[r] - h2 * ad);
      EXPECT_GT(e1 / e2, 3.5) << p.constraints()[r].name << ": " << e1 << " " << e2;
      EXPECT_LT(e1 / e2, 4.5) << p.constraints()[r].name << ": " << e1 << " " << e2;
    }
  }
}

// Stationarity of the Lagrangian with the reported multipliers, at the returned point.
double KktResidual(const LoadedProblem& lp, const ocp::SolverSummary& s,
                   const Eigen::VectorXd& c) {
  ocp::ConstrainedControlProblem p(lp.problem, lp.spec.solver.options.integrator, c);
  At(&p, c);
  Eigen::VectorXd g0;
  Eigen::MatrixXd jac;
  std::vector<int> rows(p.constraints().size());
  for (size_t r = 0; r < rows.size(); ++r) rows[r] = static_cast<int>(r);
  p.Gradients(rows, &g0, &jac);
  // grad J + sum_k nu_k grad g_k, grad g_k from the first row of functional k (sign * row).
  Eigen::VectorXd lagrangian = g0;
  std::vector<bool> seen(s.constraints.size(), false);
  for (size_t r = 0; r < rows.size(); ++r) {
    const int k = p.functional_of_row(static_cast<int>(r));
    if (seen[k]) continue;
    seen[k] = true;
    lagrangian += s.constraints[k].multiplier * p.sign_of_row(static_cast<int>(r)) *
                  jac.row(r).transpose();
  }
  // The L2 norm in the control's metric, relative to the cost gradient's.
  const double num = std::sqrt(lagrangian.dot(p.objective().ApplyInverseGram(lagrangian)));
  const double den = std::sqrt(g0.dot(p.objective().ApplyInverseGram(g0)));
  return num / den;
}

// kkt: bound on |grad L|_G / |grad J|_G (the solve's own test is relative to |J| instead).
void SolveAndCheckPd2c(ocp::Method method, const std::vector<std::string>& overrides,
                       double kkt) {
  LoadedProblem lp = LoadProblem(kPd2c, overrides);
  ocp::SolverOptions o = lp.spec.solver.options;
  o.method = method;
  ocp::SolverSummary s;
  ocp::Solution sol;
  ocp::SolveConstrained(o, lp.problem, OutputTimes(lp), Eigen::VectorXd(), &s, &sol);
  ASSERT_EQ(s.termination_type, ocp::TerminationType::kConverged) << s.message;
  ASSERT_TRUE(sol.ok) << sol.message;
  ASSERT_EQ(s.constraints.size(), 2u);
  EXPECT_NEAR(s.constraints[0].value, -1.57, 1e-8);
  EXPECT_NEAR(s.constraints[1].value, 0.0, 1e-8);
  EXPECT_TRUE(s.constraints[0].active && s.constraints[1].active);
  // The final trajectory ends there too (the last output time is tf).
  EXPECT_NEAR(sol.trajectory.q(2, sol.trajectory.t.size() - 1), -1.57, 1e-8);
  EXPECT_LT(KktResidual(lp, s, sol.coefficients), kkt);
  EXPECT_GT(sol.cost, 0.0);
}

TEST(Pd2c, IpoptMeetsTheTerminalEqualitiesAtAKktPoint) {
  SolveAndCheckPd2c(ocp::Method::kIpopt, {}, 1e-4);
}

// Acceptance against the independent minimal-coordinate reference (Radau IIA collocation,
// problems/reference/constrained_references.h): J to 1e-5 relative (issue 15), the terminal
// multipliers (same sign convention: grad J + nu^T grad g = 0) to 1e-3 relative.
TEST(Pd2c, IpoptAgreesWithTheCollocationReference) {
  const problems::ConstrainedReference* ref = problems::FindConstrainedReference("PD-2c");
  ASSERT_NE(ref, nullptr);
  LoadedProblem lp = LoadProblem(kPd2c, {});
  ocp::SolverSummary s;
  ocp::Solution sol;
  ocp::Solve(lp.spec.solver.options, lp.problem, OutputTimes(lp), Eigen::VectorXd(), &s, &sol);
  ASSERT_TRUE(sol.ok) << sol.message;
  EXPECT_NEAR(sol.cost, ref->J, 1e-5 * ref->J);
  ASSERT_EQ(s.constraints.size(), 2u);
  for (int k = 0; k < 2; ++k)
    EXPECT_NEAR(s.constraints[k].multiplier, ref->terminal_multiplier[k],
                1e-3 * std::abs(ref->terminal_multiplier[k]))
        << s.constraints[k].name;
}

TEST(Pd2c, GradientProjectionMeetsTheTerminalEqualitiesAtAKktPoint) {
  // Steepest descent in the L2 metric: J and g's noise stop it near 2e-6.
  SolveAndCheckPd2c(ocp::Method::kGradientProjection,
                    {"control.intervals=20", "solver.gradient_tolerance=1e-5"}, 1e-3);
}

double SolvedCost(const std::string& file, const std::vector<std::string>& overrides) {
  const LoadedProblem lp = LoadProblem(file, overrides);
  ocp::SolverSummary s;
  ocp::Solution sol;
  ocp::Solve(lp.spec.solver.options, lp.problem, OutputTimes(lp), Eigen::VectorXd(), &s, &sol);
  EXPECT_TRUE(sol.ok) << sol.message;
  return sol.cost;
}

// An independent check of PD-2c's J: PD-2b with the same targets as penalties of weight w
// (unconstrained, L-BFGS) approaches it as J(w) = J* - C / w + O(1 / w^2); the Richardson
// extrapolation of w = 1e6 and 1e8 must agree with the constrained J to 1e-6.
TEST(Pd2c, PenaltyLimitOfPd2bAgreesWithTheConstrainedCost) {
  const std::string pd2b = std::string(DMOC_SOURCE_DIR) + "/problems/pd-2b.yaml";
  auto penalty = [&](const std::string& w) {
    return SolvedCost(pd2b, {"parameters.alpha=" + w, "parameters.beta=" + w,
                             "cost.terminal.0.target={rod.theta: theta_d}"});
  };
  const double j6 = penalty("1e6"), j8 = penalty("1e8");
  const double limit = j8 + (j8 - j6) / 99.0;
  const double constrained = SolvedCost(kPd2c, {});
  EXPECT_LT(j8, constrained);
  EXPECT_NEAR(limit, constrained, 1e-6 * constrained) << j6 << " " << j8;
}

TEST(ConstraintOutputs, SummaryAndTrajectoryCarryTheConstraints) {
  const std::string dir = MakeTempDir();
  const apps_test::RunResult r =
      RunDmoc("solve problems/pd-2c.yaml --quiet --set control.intervals=20 --out '" + dir + "'");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const nlohmann::json j = nlohmann::json::parse(ReadFile(dir + "/summary.json"));
  EXPECT_EQ(j["stop_reason"], "CONVERGENCE");
  ASSERT_EQ(j["constraints"].size(), 2u);
  EXPECT_EQ(j["constraints"][0]["name"], "theta_end");
  EXPECT_EQ(j["constraints"][0]["kind"], "terminal");
  EXPECT_NEAR(j["constraints"][0]["value"].get<double>(), -1.57, 1e-8);
  EXPECT_EQ(j["constraints"][0]["lower"], j["constraints"][0]["upper"]);
  EXPECT_TRUE(j["constraints"][1]["multiplier"].is_number());
  EXPECT_TRUE(j["constraints"][1]["active"].get<bool>());
  const std::string csv = ReadFile(dir + "/trajectory.csv");
  const std::string header = csv.substr(0, csv.find('\n'));
  EXPECT_NE(header.find(",constraint.theta_end,constraint.omega_end"), std::string::npos) << header;
}

TEST(ConstraintOutputs, ContradictoryConstraintsEndInfeasibleWithTheOutputsWritten) {
  const std::string dir = MakeTempDir();
  std::string text = ReadFile(kPd2c);
  const std::string anchor = "  omega_end: {terminal: rod.omega, equals: 0}\n";
  text.insert(text.find(anchor) + anchor.size(), "  above: {terminal: rod.theta, lower: 0}\n");
  WriteFile(dir + "/infeasible.yaml", text);
  const apps_test::RunResult r = RunDmoc("solve infeasible.yaml --quiet --set control.intervals=10 "
                                         "--out out",
                                         dir);
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_NE(r.err.find("INFEASIBLE"), std::string::npos) << r.err;
  const nlohmann::json j = nlohmann::json::parse(ReadFile(dir + "/out/summary.json"));
  EXPECT_EQ(j["stop_reason"], "INFEASIBLE");
  EXPECT_FALSE(j["converged"].get<bool>());
}

struct BadInput {
  std::string set;
  std::string expected;  // in the one-line message
};

TEST(ConstraintInput, BadInputIsExit2NamingTheField) {
  const std::vector<BadInput> cases = {
      {"constraints.theta_end.terminal=rod.thet",
       "problems/pd-2c.yaml: constraints.theta_end.terminal: 'rod.thet'"},
      {"constraints.theta_end.terminal=u", "uses the input 'u'"},
      {"constraints.theta_end.terminal=pin.fx", "uses the multiplier 'pin.fx' of joint 'pin'"},
      {"'constraints.omega_end={terminal: rod.omega, lower: 2, upper: 1}'",
       "constraints.omega_end: lower 2 above upper 1 (contradictory bounds)"},
      {"'constraints.omega_end={terminal: rod.omega}'", "constraints.omega_end: no bound"},
      {"'constraints.omega_end={terminal: rod.omega, equals: 0, upper: 1}'",
       "constraints.omega_end.upper: 'upper' together with 'equals'"},
      {"solver.method=lbfgs", "solver.method: method lbfgs cannot impose the file's constraints"},
      {"'constraints.omega_end={terminal: rod.omega, equals: 0, tol: 1}'",
       "constraints.omega_end"},
  };
  for (const BadInput& c : cases) {
    const std::string dir = MakeTempDir();
    const apps_test::RunResult r =
        RunDmoc("solve problems/pd-2c.yaml --quiet --set " + c.set + " --out '" + dir + "/out'");
    EXPECT_EQ(r.exit_code, 2) << c.set << "\n" << r.err;
    EXPECT_NE(r.err.find(c.expected), std::string::npos) << c.set << "\n" << r.err;
    EXPECT_EQ(apps_test::CountLines(r.err), 1) << r.err;
    EXPECT_TRUE(ReadFile(dir + "/out/summary.json").empty());
  }
}

}  // namespace
}  // namespace apps
