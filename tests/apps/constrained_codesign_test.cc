// Terminal constraints together with a free final time and design variables
// (docs/free-time-and-codesign.md §5, docs/constrained-control.md §7):
//
// - the rows of ocp::ConstrainedParametricProblem (and its cost) against Richardson-extrapolated
//   central differences in c, tf and p (1e-6 relative) and the Taylor test, on a PD-2d variant
//   whose constraints depend on the variables through their bounds and their expressions and
//   on tf through t, and on MP-3d with terminal equalities;
// - PD-2d (problems/pd-2d.yaml) against the independent collocation reference
//   (problems/reference/constrained_references.h): J and tf within 1e-5, the terminal
//   equalities to 1e-8, u at the reference's sample times within 1e-3 max |u_ref|, the
//   multipliers, and the free-final-time condition w + H(tf) = 0 on the result;
// - PD-2c with its target angle a design variable: the co-design optimum against fixed-target
//   solves around it (the envelope dJ*/d theta_d = 0 and J*(theta_d*) the co-design J);
// - the outputs of a constrained free-tf solve (summary.json tf, constraints, free_final_time)
//   and an unreachable horizon (INFEASIBLE). Path and integral constraints with a free tf or
//   variables: constrained_codesign_path_test.cc.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include "apps/loaded_problem.h"
#include "apps/problem_family.h"
#include "apps/problem_file.h"
#include "ocp/constrained_solve.h"
#include "ocp/objective/constrained_parametric_problem.h"
#include "ocp/objective/gradient_check.h"
#include "ocp/solve_parametric.h"
#include "problems/reference/constrained_references.h"
#include "tests/apps/run_dmoc.h"

namespace apps_test {
namespace {

const std::string kPd2d = std::string(DMOC_SOURCE_DIR) + "/problems/pd-2d.yaml";
const std::string kPd2c = std::string(DMOC_SOURCE_DIR) + "/problems/pd-2c.yaml";
const std::string kMp3d = std::string(DMOC_SOURCE_DIR) + "/problems/mp-3d.yaml";

// One row of the constrained problem (or its cost, row -1) as an ocp::Objective, so that
// ocp::CheckGradient differences it.
class RowObjective : public ocp::Objective {
 public:
  RowObjective(ocp::ConstrainedParametricProblem* p, int row) : p_(p), row_(row) {}
  int num_parameters() const override { return p_->num_variables(); }
  Eigen::VectorXd lower_bounds() const override { return p_->lower(); }
  Eigen::VectorXd upper_bounds() const override { return p_->upper(); }
  bool Evaluate(const Eigen::VectorXd& z, double* cost, Eigen::VectorXd* gradient,
                std::string* error) override {
    double j = 0.0;
    Eigen::VectorXd values;
    if (!p_->Evaluate(z, &j, &values, error)) return false;
    *cost = row_ < 0 ? j : values[row_];
    if (!gradient) return true;
    Eigen::VectorXd gj;
    Eigen::MatrixXd jac;
    p_->Gradients(row_ < 0 ? std::vector<int>{} : std::vector<int>{row_}, &gj, &jac);
    if (!p_->gradient_error().empty()) {
      if (error) *error = p_->gradient_error();
      return false;
    }
    *gradient = row_ < 0 ? gj : Eigen::VectorXd(jac.row(0).transpose());
    return true;
  }
  Eigen::VectorXd ApplyInverseGram(const Eigen::VectorXd& b) const override {
    return p_->ApplyInverseGram(b);
  }
  const ocp::EvaluationCounters& counters() const override { return counters_; }

 private:
  ocp::ConstrainedParametricProblem* p_;
  int row_;
  ocp::EvaluationCounters counters_;
};

// The file's tree with `edit` applied, written to a temporary directory and loaded.
template <class Edit>
apps::LoadedProblem LoadEdited(const std::string& file, const std::vector<std::string>& sets,
                               Edit edit) {
  YAML::Node tree = apps::LoadYamlFile(file);
  edit(tree);
  YAML::Emitter out;
  out << tree;
  const std::string path = MakeTempDir() + "/edited.yaml";
  WriteFile(path, out.c_str());
  return apps::LoadProblem(path, sets);
}

// Tight integration with a restart at every node, as dmoc check --gradient: the differenced
// values are smooth in z to their integration error only.
const std::vector<std::string> kTight = {"solver.integrator.rtol=1e-11",
                                         "solver.integrator.atol=1e-13",
                                         "solver.integrator.restart_at_continuous_nodes=true"};

// The central differences of one report against its gradient: relative to the component, or
// to 1e-2 of the gradient's largest where the component (nearly) vanishes (omega(tf) does not
// depend on a target angle: both are 0 to rounding).
void ExpectComponentsAgree(const ocp::GradientCheckReport& r, const std::string& name, int nc) {
  const double largest = r.gradient.lpNorm<Eigen::Infinity>();
  for (int k : r.components) {
    const double fd = r.fd_gradient[k];
    EXPECT_NEAR(r.gradient[k], fd, 1e-6 * std::max(std::abs(fd), 1e-2 * largest))
        << name << ", component " << k << (k >= nc ? " (design)" : " (control)") << "\n"
        << r.log;
  }
}

struct Steps {
  double control_fd, design_fd;  // relative central-difference steps (GradientCheckOptions)
  double taylor;                 // the first Taylor step; three more, each 1/3 of the one before
};

// Every row's and the cost's gradient at z0 (its control replaced by a smooth profile away
// from the optimum) against central differences on the design components and on a few control
// coefficients, and the Taylor test along a direction over all of z. The steps keep the
// differenced values' integration noise (~1e-10 relative) far below 1e-6 of the gradient and
// the truncation of the extrapolated differences below it too.
void CheckRowGradients(const apps::LoadedProblem& p, double control_size, const Steps& steps) {
  const apps::FileProblemFamily family(p.tree, p.spec.file, p.spec);
  ocp::ConstrainedParametricProblem cp(&family, family.Space(), p.spec.tf,
                                       p.spec.solver.options.integrator);
  const int n = cp.num_variables();
  const int nc = cp.objective().num_control_coefficients();
  const int nu = p.model->nu();
  Eigen::VectorXd z = cp.start();
  for (int k = 0; k < nc; ++k) z[k] = control_size * std::sin(0.3 * (k / nu) + 1.0 + k % nu);
  ocp::GradientCheckOptions control;
  control.fd_step = steps.control_fd;
  control.components = {0, nc / 3, nc - 1};
  control.direction.resize(n);
  for (int k = 0; k < n; ++k)
    control.direction[k] = k < nc ? 0.1 * control_size * std::cos(0.2 * k) : 1.0 + 0.5 * (k - nc);
  const double e = steps.taylor;
  control.taylor_steps = {e, e / 3, e / 9, e / 27};
  ocp::GradientCheckOptions design;
  design.fd_step = steps.design_fd;
  for (int k = nc; k < n; ++k) design.components.push_back(k);
  design.taylor_steps.clear();
  for (int row = -1; row < static_cast<int>(cp.constraints().size()); ++row) {
    const std::string name = row < 0 ? "J" : cp.constraints()[row].name;
    RowObjective objective(&cp, row);
    for (const ocp::GradientCheckOptions* options : {&control, &design}) {
      const ocp::GradientCheckReport r = ocp::CheckGradient(&objective, z, *options);
      ASSERT_TRUE(r.ok) << name << ": " << r.error;
      if (std::getenv("DMOC_TEST_VERBOSE")) std::printf("%s\n%s\n", name.c_str(), r.log.c_str());
      ExpectComponentsAgree(r, name, nc);
      if (!options->taylor_steps.empty())
        EXPECT_NEAR(r.taylor_slope, 2.0, 0.1) << name << "\n" << r.log;
    }
  }
}

TEST(ConstrainedCodesignGradients, FreeFinalTimeWithVariablesInBoundsAndExpressions) {
  // PD-2d with m and l design variables, the target angle -pi/2 + phi with phi a variable (the
  // equality's bound moves), and a range constraint whose expression uses m, l and t = tf.
  const apps::LoadedProblem p = LoadEdited(kPd2d, kTight, [](YAML::Node& t) {
    t["parameters"].remove("m");
    t["parameters"].remove("l");
    t["parameters"]["theta_d"] = "-pi/2 + phi";
    t["variables"]["m"] = YAML::Load("{start: 10, lower: 5, upper: 20, scale: 10}");
    t["variables"]["l"] = YAML::Load("{start: 1, lower: 0.5, upper: 2}");
    t["variables"]["phi"] = YAML::Load("{start: 1, lower: 0.5, upper: 1.5}");
    t["control"]["intervals"] = 12;
    t["horizon"]["start"] = 0.9;
    t["constraints"]["mixed"] = YAML::Load(
        "{terminal: 'l*rod.x*rod.omega + m*sin(rod.theta)^2 + 0.3*t*rod.vy', lower: -50, "
        "upper: 50}");
  });
  CheckRowGradients(p, 40.0, {1e-3, 1e-3, 3e-3});
}

TEST(ConstrainedCodesignGradients, SpringStiffnessWithTerminalEqualities) {
  // MP-3d (k a variable) with the links at rest at tf as hard equalities and a reach range.
  std::vector<std::string> sets = kTight;
  sets.push_back("control.intervals=8");
  sets.push_back("variables.k.start=20");
  const apps::LoadedProblem p = LoadEdited(kMp3d, sets, [](YAML::Node& t) {
    t["constraints"]["w1_end"] = YAML::Load("{terminal: link1.omega, equals: 0}");
    t["constraints"]["w2_end"] = YAML::Load("{terminal: link2.omega, equals: 0}");
    t["constraints"]["reach"] =
        YAML::Load("{terminal: 'link2.x + l2*cos(link2.theta)', lower: 1.2, upper: 2}");
    t["solver"]["method"] = "ipopt";
  });
  CheckRowGradients(p, 2.0, {3e-2, 1e-3, 3e-2});
}

}  // namespace
}  // namespace apps_test

namespace apps_test {
namespace {

// The row of trajectory.csv (parsed: column name -> values) closest to time t.
struct Csv {
  std::vector<std::string> names;
  std::vector<std::vector<double>> rows;
  double At(const std::string& column, double t) const {
    int c = -1;
    for (size_t k = 0; k < names.size(); ++k)
      if (names[k] == column) c = static_cast<int>(k);
    EXPECT_GE(c, 0) << column;
    size_t best = 0;
    for (size_t r = 0; r < rows.size(); ++r)
      if (std::abs(rows[r][0] - t) < std::abs(rows[best][0] - t)) best = r;
    EXPECT_NEAR(rows[best][0], t, 1e-12 * (1.0 + std::abs(t))) << "no output at t = " << t;
    return c < 0 ? NAN : rows[best][c];
  }
};

Csv ReadCsv(const std::string& path) {
  Csv out;
  const std::string text = ReadFile(path);
  size_t begin = 0;
  bool header = true;
  while (begin < text.size()) {
    size_t end = text.find('\n', begin);
    if (end == std::string::npos) end = text.size();
    const std::string line = text.substr(begin, end - begin);
    begin = end + 1;
    if (line.empty()) continue;
    std::vector<std::string> cells;
    size_t at = 0;
    while (true) {
      const size_t comma = line.find(',', at);
      cells.push_back(line.substr(at, comma == std::string::npos ? std::string::npos : comma - at));
      if (comma == std::string::npos) break;
      at = comma + 1;
    }
    if (header) {
      out.names = cells;
      header = false;
      continue;
    }
    std::vector<double> row;
    for (const std::string& c : cells) row.push_back(std::stod(c));
    out.rows.push_back(row);
  }
  return out;
}

// PD-2d solved by `dmoc solve` (IPOPT, the file's settings): the acceptance of issue 15 on its
// outputs.
TEST(Pd2d, MeetsTheCollocationReferenceAndTheFreeFinalTimeCondition) {
  const problems::ConstrainedReference* ref = problems::FindConstrainedReference("PD-2d");
  ASSERT_NE(ref, nullptr);
  const std::string dir = MakeTempDir();
  const RunResult r = RunDmoc("solve '" + kPd2d + "' --quiet --out '" + dir + "/out'");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const nlohmann::json s = nlohmann::json::parse(ReadFile(dir + "/out/summary.json"));
  EXPECT_EQ(s["stop_reason"], "CONVERGENCE");
  const double j = s["J"].get<double>(), tf = s["tf"].get<double>();
  EXPECT_NEAR(j, ref->J, 1e-5 * ref->J);
  EXPECT_NEAR(tf, ref->tf, 1e-5 * ref->tf);
  EXPECT_NEAR(s["J_final_time"].get<double>(), tf, 1e-14);
  // The terminal equalities, and their multipliers against the reference's (the same
  // convention: dJ*/d target = -nu; measured within 7e-6 relative).
  const nlohmann::json& c = s["constraints"];
  ASSERT_EQ(c.size(), 2u);
  EXPECT_NEAR(c[0]["value"].get<double>(), -M_PI / 2 + 1.0, 1e-8);
  EXPECT_NEAR(c[1]["value"].get<double>(), 0.0, 1e-8);
  for (int k = 0; k < 2; ++k)
    EXPECT_NEAR(c[k]["multiplier"].get<double>(), ref->terminal_multiplier[k],
                1e-4 * std::abs(ref->terminal_multiplier[k]))
        << c[k]["name"];
  // The free-final-time condition on the result: w + H(tf) = 0 with H from the Lagrangian's
  // adjoint (measured 3.3e-6 of J per unit time, H constant along the optimum to 4.2e-6).
  const nlohmann::json& h = s["free_final_time"];
  EXPECT_LT(h["relative_residual"].get<double>(), 1e-4) << h.dump();
  EXPECT_LT(h["relative_H_spread"].get<double>(), 1e-4) << h.dump();
  EXPECT_NEAR(h["H_tf"].get<double>(), -1.0, 1e-4 * j / tf);
  // u at the reference's sample times (the same fractions of the horizon: nodes of the grid),
  // and the final state in trajectory.csv.
  const Csv csv = ReadCsv(dir + "/out/trajectory.csv");
  for (int i = 0; i < 5; ++i) {
    const double t = ref->t_samples[i] / ref->tf * tf;
    EXPECT_NEAR(csv.At("u", t), ref->u_samples[i][0], 1e-3 * ref->max_abs_u) << "t = " << t;
  }
  EXPECT_NEAR(csv.At("rod.theta", tf), -M_PI / 2 + 1.0, 1e-8);
  EXPECT_NEAR(csv.At("constraint.omega_end", tf), 0.0, 1e-8);
}

// A time no control within the torque limit can reach the target in: INFEASIBLE (exit 1) with
// the least-violation point written, tf at its upper bound.
TEST(Pd2d, UnreachableInTheHorizonBoundIsInfeasible) {
  const std::string dir = MakeTempDir();
  const RunResult r = RunDmoc("solve '" + kPd2d + "' --quiet --set horizon.upper=0.3 --set "
                              "horizon.start=0.3 --out '" + dir + "/out'");
  ASSERT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_NE(r.err.find("INFEASIBLE"), std::string::npos) << r.err;
  const nlohmann::json s = nlohmann::json::parse(ReadFile(dir + "/out/summary.json"));
  EXPECT_EQ(s["stop_reason"], "INFEASIBLE");
  EXPECT_NEAR(s["tf"].get<double>(), 0.3, 1e-6);
  EXPECT_GT(std::abs(s["constraints"][0]["value"].get<double>() - (-M_PI / 2 + 1.0)), 1e-2);
}

// PD-2c (20 intervals) with a torsional spring ground-rod of stiffness k in [-100, 200], a
// design variable, and the hard terminal equalities.
apps::LoadedProblem Pd2cWithSpring(const std::string& k) {
  return LoadEdited(kPd2c, {"control.intervals=20"}, [&k](YAML::Node& t) {
    if (k.empty()) {
      t["variables"]["k"] = YAML::Load("{start: 0, lower: -100, upper: 200, scale: 100}");
    } else {
      t["parameters"]["k"] = k;
    }
    t["forces"]["spring"] =
        YAML::Load("{type: torsional, body: rod, other: ground, stiffness: k, rest_angle: 0}");
  });
}

double FixedSpringOptimum(double k) {
  char text[64];
  std::snprintf(text, sizeof text, "%.17g", k);
  const apps::LoadedProblem lp = Pd2cWithSpring(text);
  ocp::SolverSummary s;
  ocp::Solution sol;
  ocp::SolveConstrained(lp.spec.solver.options, lp.problem, apps::OutputTimes(lp),
                        Eigen::VectorXd(), &s, &sol);
  EXPECT_EQ(s.termination_type, ocp::TerminationType::kConverged) << s.message;
  return sol.cost;
}

// Constraints with a design variable: the co-design optimum (k*, J*) against solves of the
// fixed-k problem (SolveConstrained, no design variables) around it: J at k* is the co-design
// J, and the parabola through k* - h, k*, k* + h has its vertex at k* (dJ*/dk = 0 there, to
// 2e-6 of k*).
TEST(ConstrainedCodesign, SpringOnPd2cAgainstFixedStiffnessSolves) {
  const apps::LoadedProblem p = Pd2cWithSpring("");
  const apps::FileProblemFamily family(p.tree, p.spec.file, p.spec);
  ocp::SolverSummary summary;
  ocp::ParametricSolution result;
  ocp::SolveParametric(p.spec.solver.options, family, family.Space(), p.spec.tf,
                       Eigen::VectorXd(), [](const ocp::Problem& q) { return apps::OutputTimes(q); },
                       &summary, &result);
  ASSERT_EQ(summary.termination_type, ocp::TerminationType::kConverged) << summary.message;
  ASSERT_TRUE(result.solution.ok) << result.solution.message;
  ASSERT_EQ(summary.constraints.size(), 2u);
  EXPECT_NEAR(summary.constraints[0].value, -1.57, 1e-8);
  EXPECT_NEAR(summary.constraints[1].value, 0.0, 1e-8);
  const double k = result.variables[0], j = result.solution.cost;
  EXPECT_GT(k, 10.0);  // interior (measured 50.13): the bounds are not what stops it
  EXPECT_LT(k, 150.0);
  EXPECT_FALSE(result.free_time.computed);  // tf is fixed
  // The parabola's vertex is off k* by O(h^2 J'''/J'') (measured 2.9e-3 at h = 2, 7e-6 at
  // h = 0.5).
  const double h = 0.5;
  const double j0 = FixedSpringOptimum(k), jm = FixedSpringOptimum(k - h),
               jp = FixedSpringOptimum(k + h);
  EXPECT_NEAR(j0, j, 1e-8 * j);
  const double curvature = (jp - 2 * j0 + jm) / (h * h);
  ASSERT_GT(curvature, 0.0);
  const double vertex = k - (jp - jm) / (2 * h * curvature);
  EXPECT_NEAR(vertex, k, 1e-4) << "J(k - h) " << jm << ", J(k) " << j0 << ", J(k + h) " << jp;
}

}  // namespace
}  // namespace apps_test
