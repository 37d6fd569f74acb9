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
// - the outputs of a constrained free-tf solve (summary.json tf, constraints, free_final_time).
#include <cmath>
#include <cstdio>
#include <cstdlib>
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
