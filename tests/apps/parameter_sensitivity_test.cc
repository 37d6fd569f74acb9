// Parameter and final-time sensitivities of the adjoint (docs/free-time-and-codesign.md §2, §3):
// dJ/dp and dJ/dtf of ocp::ParametricObjective, for variables of catalogue files, against
// central differences of J (Richardson-extrapolated, 1e-6 relative) and the Taylor test. The
// variables chosen reach every path of the derivative: a mass (M, the inertia m l^2 / 3, the
// weight), a length (joint points, the initial state through the consistency projection, the
// terminal targets, the inertia), gravity, a torsional spring's stiffness, a terminal weight,
// an initial state the projection has to move (the constraint-curvature terms), the final time.
// Integrated at rtol 1e-11 with a restart at every node, as `dmoc check --gradient` does: J is
// smooth in z only to its integration error.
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
#include "ocp/objective/gradient_check.h"
#include "ocp/objective/parametric_objective.h"
#include "tests/apps/run_dmoc.h"

namespace apps_test {
namespace {

// The file with the named parameters turned into variables (start: their expression), with
// `edit` applied to the tree, written into a temporary directory and loaded with the overrides.
template <class Edit>
apps::LoadedProblem LoadVariant(const std::string& file, const std::vector<std::string>& names,
                                const std::vector<std::string>& overrides, Edit edit) {
  YAML::Node tree = apps::LoadYamlFile(file);
  for (const std::string& name : names) {
    const std::string start = tree["parameters"][name].as<std::string>();
    tree["parameters"].remove(name);
    tree["variables"][name]["start"] = start;
  }
  edit(tree);
  YAML::Emitter out;
  out << tree;
  const std::string path = MakeTempDir() + "/variant.yaml";
  WriteFile(path, out.c_str());
  std::vector<std::string> sets = {"solver.integrator.rtol=1e-11", "solver.integrator.atol=1e-13",
                                   "solver.integrator.restart_at_continuous_nodes=true"};
  sets.insert(sets.end(), overrides.begin(), overrides.end());
  return apps::LoadProblem(path, sets);
}

apps::LoadedProblem LoadVariant(const std::string& file, const std::vector<std::string>& names,
                                const std::vector<std::string>& overrides) {
  return LoadVariant(file, names, overrides, [](YAML::Node&) {});
}

// A control away from the optimum and from zero: a smooth profile per input.
Eigen::VectorXd SomeControl(int n, int nu, double size) {
  Eigen::VectorXd c(n);
  for (int k = 0; k < n; ++k) c[k] = size * std::sin(0.3 * (k / nu) + 1.0 + k % nu);
  return c;
}

struct Checked {
  ocp::GradientCheckReport report;
  int nc = 0;
};

// The check of the design components of z (control fixed at SomeControl): central differences
// on each of them, the Taylor test along the design directions only.
Checked CheckDesignGradient(const apps::LoadedProblem& p, double control_size, double fd_step) {
  const apps::FileProblemFamily family(p.tree, p.spec.file, p.spec);
  ocp::ParametricObjective objective(&family, family.Space(), p.spec.tf,
                                     p.spec.solver.options.integrator);
  Checked out;
  out.nc = objective.num_control_coefficients();
  const int n = objective.num_parameters();
  Eigen::VectorXd z = objective.Start();
  z.head(out.nc) = SomeControl(out.nc, p.model->nu(), control_size);
  ocp::GradientCheckOptions gc;
  gc.fd_step = fd_step;
  for (int k = out.nc; k < n; ++k) gc.components.push_back(k);
  gc.direction = Eigen::VectorXd::Zero(n);
  for (int k = out.nc; k < n; ++k) gc.direction[k] = 1.0 + 0.5 * (k - out.nc);
  gc.taylor_steps = {3e-3, 1e-3, 3e-4, 1e-4};
  out.report = ocp::CheckGradient(&objective, z, gc);
  return out;
}

void ExpectAgrees(const Checked& c, double tolerance = 1e-6) {
  ASSERT_TRUE(c.report.ok) << c.report.error;
  if (std::getenv("DMOC_TEST_VERBOSE")) std::printf("%s\n", c.report.log.c_str());
  for (int k : c.report.components) {
    const double g = c.report.gradient[k], fd = c.report.fd_gradient[k];
    EXPECT_NEAR(g, fd, tolerance * std::abs(fd)) << "component " << k - c.nc << "\n" << c.report.log;
  }
  EXPECT_NEAR(c.report.taylor_slope, 2.0, 0.1) << c.report.log;
}

TEST(ParameterSensitivity, PendulumMassLengthAndGravity) {
  // PD-2b: m (mass, inertia, weight), l (joint point [-l, 0], the initial state, the targets
  // l cos(theta_d), l sin(theta_d), the inertia), gravity g and the terminal weight alpha.
  const apps::LoadedProblem p = LoadVariant(
      "problems/pd-2b.yaml", {"m", "l", "alpha"}, {"control.intervals=20"}, [](YAML::Node& t) {
        t["variables"]["g"]["start"] = "9.81";
        t["gravity"] = YAML::Load("[0, -g]");
      });
  ExpectAgrees(CheckDesignGradient(p, 20.0, 1e-3));
}

TEST(ParameterSensitivity, ProjectedInitialState) {
  // PD-2b with an initial position off the constraint by 1e-3 l: the consistency projection
  // moves it (its multiplier and the constraint curvature enter dq0), and theta0 is held.
  const apps::LoadedProblem p = LoadVariant(
      "problems/pd-2b.yaml", {"l", "theta0"}, {"control.intervals=20"}, [](YAML::Node& t) {
        t["bodies"]["rod"]["position"] = YAML::Load("[1.001*l*cos(theta0), l*sin(theta0)]");
      });
  ExpectAgrees(CheckDesignGradient(p, 20.0, 1e-3));
}

TEST(ParameterSensitivity, ManipulatorSpringAndLinkLength) {
  // MP-3d's spring at k = 20 (start away from the bound) and MP-3b's first half-length l1,
  // which moves both joints' points, link2's initial position and the targets.
  const apps::LoadedProblem p = LoadVariant(
      "problems/mp-3d.yaml", {"l1"}, {"control.intervals=12", "variables.k.start=20"});
  ExpectAgrees(CheckDesignGradient(p, 2.0, 1e-3));
}

TEST(ParameterSensitivity, FreeFinalTime) {
  // PD-2b with tf free at 1.2 and a final-time cost: dJ/dtf = (integral g dt - integral
  // (a_q^T v + a_v^T M v') dt) / (tf - t0) + w, the control fixed on the grid in s.
  const apps::LoadedProblem p = LoadVariant(
      "problems/pd-2b.yaml", {"m"}, {"control.intervals=20"}, [](YAML::Node& t) {
        t["horizon"] = YAML::Load("{t0: 0, tf: free, start: 1.2, lower: 0.5, upper: 2}");
        t["cost"]["terminal"].push_back(YAML::Load("{type: final_time, weight: 3}"));
      });
  ExpectAgrees(CheckDesignGradient(p, 20.0, 1e-3));
}

}  // namespace
}  // namespace apps_test
