// Path and integral constraints together with a free final time and design variables
// (docs/free-time-and-codesign.md §6, docs/constrained-control.md §8):
//
// every row of ocp::ConstrainedParametricProblem against Richardson-extrapolated central
// differences in c, tf and p (1e-6 relative) and the Taylor test: PD-2d with the mass and a
// ground spring's stiffness as variables, a bound on the pivot force, a range constraint whose
// expression uses t, a variable and the input, and an integral constraint whose integrand uses
// a variable and a multiplier; MP-3d (k) with a bound on the shoulder force. PD-2e solved:
// pd2e_test.cc.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "apps/loaded_problem.h"
#include "apps/problem_family.h"
#include "apps/problem_file.h"
#include "ocp/objective/constrained_parametric_problem.h"
#include "ocp/objective/gradient_check.h"
#include "tests/apps/run_dmoc.h"

namespace apps_test {
namespace {

const std::string kPd2d = std::string(DMOC_SOURCE_DIR) + "/problems/pd-2d.yaml";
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

// Tight integration with a restart at every node: the differenced values are smooth in z to
// their integration error only.
const std::vector<std::string> kTight = {"solver.integrator.rtol=1e-11",
                                         "solver.integrator.atol=1e-13",
                                         "solver.integrator.restart_at_continuous_nodes=true"};

// Relative to the component, or to 1e-2 of the gradient's largest where it (nearly) vanishes.
void ExpectComponentsAgree(const ocp::GradientCheckReport& r, const std::string& name, int nc) {
  const double largest = r.gradient.lpNorm<Eigen::Infinity>();
  for (int k : r.components) {
    const double fd = r.fd_gradient[k];
    EXPECT_NEAR(r.gradient[k], fd, 1e-6 * std::max(std::abs(fd), 1e-2 * largest))
        << name << ", component " << k << (k >= nc ? " (design)" : " (control)") << "\n"
        << r.log;
  }
}

// Every row's and the cost's gradient at z (the control a smooth profile of size control_size)
// against central differences on the design components and three control coefficients, and
// the Taylor test along a direction over all of z (first step taylor, then 1/3 of the one
// before, three times). rows_every: check every this many-th row (the path groups' points are
// alike; the first and last row are always checked). last_component: the last control
// coefficient checked is this fraction of the way (1: the last; a point's value does not depend
// on coefficients whose B-splines start after it, where the adjoint's 0 is exact and the
// differences are integration noise, ~2e-8 of the row's largest component on MP-3d).
void CheckRowGradients(const apps::LoadedProblem& p, double control_size, double control_fd,
                       double design_fd, double taylor, int rows_every,
                       double last_component = 1.0) {
  const apps::FileProblemFamily family(p.tree, p.spec.file, p.spec);
  ocp::ConstrainedParametricProblem cp(&family, family.Space(), p.spec.tf,
                                       p.spec.solver.options.integrator);
  const int n = cp.num_variables();
  const int nc = cp.objective().num_control_coefficients();
  const int nu = p.model->nu();
  Eigen::VectorXd z = cp.start();
  for (int k = 0; k < nc; ++k) z[k] = control_size * std::sin(0.3 * (k / nu) + 1.0 + k % nu);
  ocp::GradientCheckOptions control;
  control.fd_step = control_fd;
  control.components = {0, nc / 3,
                        std::min(nc - 1, static_cast<int>(last_component * (nc - 1)))};
  control.direction.resize(n);
  for (int k = 0; k < n; ++k)
    control.direction[k] = k < nc ? 0.1 * control_size * std::cos(0.2 * k) : 1.0 + 0.5 * (k - nc);
  control.taylor_steps = {taylor, taylor / 3, taylor / 9, taylor / 27};
  ocp::GradientCheckOptions design;
  design.fd_step = design_fd;
  for (int k = nc; k < n; ++k) design.components.push_back(k);
  design.taylor_steps.clear();
  const int rows = static_cast<int>(cp.constraints().size());
  for (int row = -1; row < rows; ++row) {
    if (row >= 0 && row % rows_every != 0 && row != rows - 1) continue;
    const std::string name = row < 0 ? "J" : cp.constraints()[row].name;
    RowObjective objective(&cp, row);
    for (const ocp::GradientCheckOptions* options : {&control, &design}) {
      const ocp::GradientCheckReport r = ocp::CheckGradient(&objective, z, *options);
      ASSERT_TRUE(r.ok) << name << ": " << r.error;
      if (std::getenv("DMOC_TEST_VERBOSE")) std::printf("%s\n%s\n", name.c_str(), r.log.c_str());
      ExpectComponentsAgree(r, name, nc);
      if (!options->taylor_steps.empty()) {
        EXPECT_NEAR(r.taylor_slope, 2.0, 0.1) << name << "\n" << r.log;
      }
    }
  }
}

TEST(ConstrainedCodesignPathGradients, FreeTfMassAndSpringWithPathAndIntegralConstraints) {
  // PD-2d with its mass and a ground spring's stiffness as variables (both move the pivot
  // force at a fixed state: dlambda/dp), the pivot force bounded on a grid of 9 intervals (its
  // points inside the 12 control intervals), a range on an expression of t, m, the input and a
  // multiplier (grid 7), and an integral whose integrand uses m and a multiplier.
  const apps::LoadedProblem p = LoadEdited(kPd2d, kTight, [](YAML::Node& t) {
    t["parameters"].remove("m");
    t["variables"]["m"] = YAML::Load("{start: 10, lower: 5, upper: 20, scale: 10}");
    t["variables"]["k"] = YAML::Load("{start: 20, lower: -100, upper: 200, scale: 100}");
    t["forces"]["spring"] =
        YAML::Load("{type: torsional, body: rod, other: ground, stiffness: k, rest_angle: 0}");
    t["control"]["intervals"] = 12;
    t["horizon"]["start"] = 0.9;
    t["constraints"]["force"] =
        YAML::Load("{path: 'sqrt(pin.fx^2 + pin.fy^2)', upper: 400, grid: 9}");
    t["constraints"]["mixed"] = YAML::Load(
        "{path: 'rod.omega*t + m*pin.fy/100 + 0.01*u*rod.vx', lower: -100, upper: 100, grid: 7}");
    t["constraints"]["effort"] =
        YAML::Load("{integral: 'u^2 + 0.01*pin.fx^2 + m*rod.omega^2', upper: 1e6}");
  });
  CheckRowGradients(p, 40.0, 1e-3, 1e-3, 3e-3, 1);
}

TEST(ConstrainedCodesignPathGradients, SpringStiffnessWithAShoulderForceBound) {
  // MP-3d (k a variable, fixed tf) with the shoulder force bounded on a grid of 12 intervals
  // over 8 control intervals.
  std::vector<std::string> sets = kTight;
  sets.push_back("control.intervals=8");
  sets.push_back("variables.k.start=20");
  const apps::LoadedProblem p = LoadEdited(kMp3d, sets, [](YAML::Node& t) {
    t["constraints"]["force"] =
        YAML::Load("{path: 'sqrt(shoulder.fx^2 + shoulder.fy^2)', upper: 40, grid: 12}");
    t["solver"]["method"] = "ipopt";
  });
  CheckRowGradients(p, 2.0, 3e-2, 1e-3, 3e-2, 3, 0.2);
}

}  // namespace
}  // namespace apps_test
