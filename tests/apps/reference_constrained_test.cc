// dmoc reference on the files with constraints, design variables or a free final time: the
// collocation reference (problems/reference/collocation_reference.h) solves exactly the file's
// problem, so its J, k, constraint values and multipliers equal the committed values of
// constrained_references.h (which came from CollocationCase::Catalogue on finer meshes);
// an element it cannot represent is exit 2 naming it, nothing written. Also the constraint
// figure of --plot.
#include <cmath>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "apps/loaded_problem.h"
#include "apps/plot_constraints.h"
#include "apps/reference_collocation_builder.h"
#include "problems/reference/collocation_case.h"
#include "problems/reference/constrained_references.h"
#include "tests/apps/run_dmoc.h"

namespace apps_test {
namespace {

void ExpectRefused(const std::string& args, const std::string& fragment) {
  const std::string out = MakeTempDir() + "/out";
  const RunResult r = RunDmoc("reference " + args + " --quiet --out '" + out + "'");
  EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
  EXPECT_EQ(CountLines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find(fragment), std::string::npos) << r.err;
  EXPECT_TRUE(ReadFile(out + "/summary.json").empty());
}

nlohmann::json Reference(const std::string& args, const std::string& out) {
  const RunResult r = RunDmoc("reference " + args + " --quiet --out '" + out + "'");
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  return nlohmann::json::parse(ReadFile(out + "/summary.json"), nullptr, false);
}

double Relative(double a, double b) { return std::abs(a - b) / std::max(1.0, std::abs(b)); }

// The file's problem is the catalogue's: every field the reference reads.
TEST(ConstrainedReference, Pd2cFileMapsOntoTheCatalogueCase) {
  const apps::LoadedProblem p = apps::LoadProblem(SourcePath("problems/pd-2c.yaml"), {});
  ASSERT_TRUE(apps::NeedsCollocationReference(p.spec));
  const problems::CollocationCase c = apps::BuildCollocationCase(p).problem;
  const problems::CollocationCase want = problems::CollocationCase::Catalogue("PD-2c");
  EXPECT_EQ(c.family, want.family);
  EXPECT_EQ(c.pd.mass, want.pd.mass);
  EXPECT_EQ(c.pd.half_length, want.pd.half_length);
  EXPECT_EQ(c.gravity, want.gravity);
  EXPECT_EQ(c.x0, want.x0);
  EXPECT_EQ(c.tf, want.tf);
  EXPECT_EQ(c.control_weight, want.control_weight);
  EXPECT_EQ(c.lambda_weight, want.lambda_weight);
  EXPECT_EQ(c.alpha, 0.0);
  EXPECT_EQ(c.beta, 0.0);
  EXPECT_EQ(c.terminal_state, want.terminal_state);
  EXPECT_FALSE(c.free_tf);
  EXPECT_FALSE(c.free_k);
  EXPECT_FALSE(c.has_force_bound());
}

TEST(ConstrainedReference, Pd2cEqualsTheCommittedReference) {
  const problems::ConstrainedReference* ref = problems::FindConstrainedReference("PD-2c");
  const std::string out = MakeTempDir();
  const nlohmann::json s = Reference("problems/pd-2c.yaml", out);
  ASSERT_TRUE(s.is_object());
  EXPECT_LT(std::abs(s["J"].get<double>() - ref->J), 1e-6 * ref->J) << s["J"];
  ASSERT_EQ(s["constraints"].size(), 2u);
  const char* names[2] = {"theta_end", "omega_end"};
  const double values[2] = {-1.57, 0.0};
  for (int a = 0; a < 2; ++a) {
    const nlohmann::json& c = s["constraints"][a];
    EXPECT_EQ(c["name"], names[a]);
    EXPECT_EQ(c["kind"], "terminal");
    EXPECT_NEAR(c["value"].get<double>(), values[a], 1e-9);
    EXPECT_LT(Relative(c["multiplier"].get<double>(), ref->terminal_multiplier[a]), 1e-6)
        << c["multiplier"];
  }
  const std::string csv = ReadFile(out + "/trajectory.csv");
  EXPECT_NE(csv.find("constraint.theta_end"), std::string::npos);
  EXPECT_NE(csv.find("constraint.omega_end"), std::string::npos);
}

TEST(ConstrainedReference, Mp3dEqualsTheCommittedReference) {
  const problems::ConstrainedReference* ref = problems::FindConstrainedReference("MP-3d");
  const nlohmann::json s = Reference("problems/mp-3d.yaml", MakeTempDir());
  ASSERT_TRUE(s.is_object());
  EXPECT_LT(std::abs(s["J"].get<double>() - ref->J), 1e-6 * ref->J) << s["J"];
  EXPECT_LT(std::abs(s["variables"]["k"].get<double>() - ref->k), 1e-6 * ref->k)
      << s["variables"];
}

// PD-2d: free tf, |u| <= 150, J = tf + 1e-3/2 int u^2, terminal equalities.
TEST(ConstrainedReference, Pd2dFreeTimeEqualsTheCommittedReference) {
  const problems::ConstrainedReference* ref = problems::FindConstrainedReference("PD-2d");
  const std::string file = SourcePath("problems/pd-2d.yaml");
  const apps::LoadedProblem p = apps::LoadProblem(file, {});
  const problems::CollocationCase c = apps::BuildCollocationCase(p).problem;
  const problems::CollocationCase want = problems::CollocationCase::Catalogue("PD-2d");
  EXPECT_TRUE(c.free_tf);
  EXPECT_EQ(c.tf_lower, want.tf_lower);
  EXPECT_EQ(c.tf_upper, want.tf_upper);
  EXPECT_EQ(c.tf_weight, want.tf_weight);
  EXPECT_EQ(c.control_bound, want.control_bound);
  EXPECT_EQ(c.control_weight, want.control_weight);
  EXPECT_NEAR(c.terminal_state[0], want.terminal_state[0], 1e-15);
  const nlohmann::json s = Reference("'" + file + "'", MakeTempDir());
  ASSERT_TRUE(s.is_object());
  EXPECT_LT(std::abs(s["J"].get<double>() - ref->J), 1e-6 * ref->J) << s["J"];
  EXPECT_NEAR(s["tf"].get<double>(), ref->tf, 1e-6 * ref->tf) << s["tf"];
  for (int a = 0; a < 2; ++a)
    EXPECT_LT(Relative(s["constraints"][a]["multiplier"].get<double>(),
                       ref->terminal_multiplier[a]), 1e-6);
}

// An affine function of a state entry is that entry's equality: its multiplier scales by 1/a.
TEST(ConstrainedReference, AnAffineTerminalFunctionIsThatEquality) {
  const problems::ConstrainedReference* ref = problems::FindConstrainedReference("PD-2c");
  const nlohmann::json s = Reference(
      "problems/pd-2c.yaml --set 'constraints.theta_end.terminal=2*rod.theta + 1' "
      "--set constraints.theta_end.equals=-2.14", MakeTempDir());
  ASSERT_TRUE(s.is_object());
  EXPECT_LT(std::abs(s["J"].get<double>() - ref->J), 1e-6 * ref->J);
  EXPECT_LT(Relative(s["constraints"][0]["multiplier"].get<double>(),
                     ref->terminal_multiplier[0] / 2.0), 1e-6);
}

TEST(ConstrainedReference, RefusesATerminalFunctionItDoesNotHave) {
  ExpectRefused("problems/pd-2c.yaml --set constraints.theta_end.terminal=rod.x",
                "problems/pd-2c.yaml: constraints.theta_end: the reference imposes terminal "
                "equalities on one of 'rod.theta', 'rod.omega'");
}

TEST(ConstrainedReference, RefusesATerminalInequality) {
  const std::string file = EditedCopy("pd-2c.yaml", "omega_end: {terminal: rod.omega, equals: 0}",
                                      "omega_end: {terminal: rod.omega, lower: 0}");
  ExpectRefused("'" + file + "'", "constraints.omega_end: the reference imposes terminal "
                                  "equalities only");
}

TEST(ConstrainedReference, RefusesDependentAndMissingTerminalEqualities) {
  ExpectRefused("problems/pd-2c.yaml --set constraints.omega_end.terminal=rod.theta",
                "constraints.omega_end: imposes 'rod.theta' again (constraints.theta_end)");
  const std::string file = EditedCopy("pd-2c.yaml", "  omega_end: {terminal: rod.omega, equals: 0}\n", "");
  ExpectRefused("'" + file + "'", "pd-2c.yaml: constraints: the reference imposes terminal "
                                  "equalities on all of 'rod.theta', 'rod.omega' or on none; "
                                  "none is on 'rod.omega'");
}

TEST(ConstrainedReference, RefusesASpringOrVariableItDoesNotHave) {
  ExpectRefused("problems/mp-3d.yaml --set forces.spring.damping=1",
                "problems/mp-3d.yaml: forces.spring.damping: the reference's torsional spring "
                "has no damping");
  ExpectRefused("problems/mp-3d.yaml --set bodies.link2.mass=1+0.01*k",
                "problems/mp-3d.yaml: variables.k: the reference optimises a variable only as "
                "the stiffness of 'forces.spring'; 'k' changes bodies.link2.mass");
  const std::string second = EditedCopy(
      "mp-3d.yaml", "forces:\n",
      "forces:\n  extra: {type: torsional, body: link2, other: link1, stiffness: 3}\n");
  ExpectRefused("'" + second + "'", "mp-3d.yaml: forces.extra: the reference model has no force "
                                    "elements");
}

TEST(ConstrainedReference, RefusesUnequalControlBounds) {
  const std::string file = EditedCopy("pd-2c.yaml", "  initial_guess: {u: 0}\n",
                                      "  initial_guess: {u: 0}\n  bounds: {u: [-50, 40]}\n");
  ExpectRefused("'" + file + "'", "pd-2c.yaml: control.bounds: the reference bounds every input "
                                  "by the same |u| <= b");
}

TEST(ConstrainedReference, Mp3cEqualsTheCommittedReference) {
  const problems::ConstrainedReference* ref = problems::FindConstrainedReference("MP-3c");
  const apps::LoadedProblem p = apps::LoadProblem(SourcePath("problems/mp-3c.yaml"), {});
  const problems::CollocationCase c = apps::BuildCollocationCase(p).problem;
  const problems::CollocationCase want = problems::CollocationCase::Catalogue("MP-3c");
  EXPECT_EQ(c.force_bound, want.force_bound);
  EXPECT_EQ(c.terminal_state, want.terminal_state);
  EXPECT_EQ(c.alpha, 0.0);
  EXPECT_EQ(c.lambda_weight, want.lambda_weight);
  const std::string out = MakeTempDir();
  const nlohmann::json s = Reference("problems/mp-3c.yaml --plot", out);
  ASSERT_TRUE(s.is_object());
  EXPECT_LT(std::abs(s["J"].get<double>() - ref->J), 1e-6 * ref->J) << s["J"];
  ASSERT_EQ(s["constraints"].size(), 5u);
  for (int a = 0; a < 4; ++a)  // the control's kink at the arc's end limits these to 1e-3
    EXPECT_LT(Relative(s["constraints"][a]["multiplier"].get<double>(),
                       ref->terminal_multiplier[a]), 1e-3) << a;
  const nlohmann::json& force = s["constraints"][4];
  EXPECT_EQ(force["kind"], "path");
  // The value is the largest force on the reference's fine output grid: the collocation holds
  // the bound at its points only, and between them it overshoots by 2.9e-4 relative on 320
  // intervals (measured), while its J is converged to ~1e-10 (docs/catalogue.md §7).
  EXPECT_LT(force["value"].get<double>(), 24.0 * (1.0 + 1e-3));
  EXPECT_GT(force["value"].get<double>(), 24.0 - 1e-6);
  EXPECT_NEAR(force["multiplier"].get<double>(), ref->path_multiplier_integral, 1e-3);
  EXPECT_TRUE(force["active"].get<bool>());
  EXPECT_GT(ReadFile(out + "/constraints.png").size(), 1000u);
}

TEST(ConstrainedReference, RefusesAPathConstraintItDoesNotHave) {
  ExpectRefused("problems/mp-3c.yaml --set 'constraints.shoulder.path=sqrt(elbow.fx^2 + elbow.fy^2)'",
                "problems/mp-3c.yaml: constraints.shoulder: the reference's one path constraint is "
                "an upper bound on sqrt(shoulder.fx^2 + shoulder.fy^2)");
  ExpectRefused("problems/mp-3c.yaml --set 'constraints.shoulder.path=shoulder.fx^2 + shoulder.fy^2'",
                "cannot represent 'shoulder.fx^2 + shoulder.fy^2'");
  const std::string file = EditedCopy("mp-3c.yaml", "upper: F_max", "lower: F_max - 23");
  ExpectRefused("'" + file + "'", "mp-3c.yaml: constraints.shoulder: the reference bounds "
                                  "sqrt(shoulder.fx^2 + shoulder.fy^2) from above only");
}

TEST(ConstraintPlot, UnitsOfOneQuantityExpressions) {
  const apps::LoadedProblem p = apps::LoadProblem(
      SourcePath("problems/pd-2c.yaml"),
      {"constraints.theta_end.terminal=-rod.theta"});
  EXPECT_EQ(apps::ConstraintUnit(p.spec, p.spec.constraints[0]), "rad");
  EXPECT_EQ(apps::ConstraintUnit(p.spec, p.spec.constraints[1]), "rad/s");
  apps::ConstraintSpec force = p.spec.constraints[0];
  force.expression = "sqrt(pin.fx^2 + pin.fy^2)";
  EXPECT_EQ(apps::ConstraintUnit(p.spec, force), "N");
  force.expression = "rod.x * rod.omega";
  EXPECT_EQ(apps::ConstraintUnit(p.spec, force), "");
  force.expression = "l * rod.omega";  // l = 1 m: a velocity in m/s, not rod.omega's rad/s
  EXPECT_EQ(apps::ConstraintUnit(p.spec, force), "");
}

// --plot writes the constraint figure in every format, for the reference and for a simulation.
TEST(ConstraintPlot, WrittenByReferenceAndSimulateInEachFormat) {
  for (const char* format : {"png", "pdf", "svg"}) {
    const std::string out = MakeTempDir();
    const RunResult r = RunDmoc(std::string("reference problems/pd-2c.yaml --quiet --plot --format ") +
                                format + " --out '" + out + "'");
    ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
    EXPECT_GT(ReadFile(out + "/constraints." + format).size(), 1000u) << format;
  }
  const std::string out = MakeTempDir();
  const RunResult r = RunDmoc("simulate problems/pd-2c.yaml --plot --format svg --out '" +
                              out + "'");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const std::string svg = ReadFile(out + "/constraints.svg");
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  // No constraint figure for a file without constraints.
  const std::string plain = MakeTempDir();
  ASSERT_EQ(RunDmoc("simulate problems/pd-2b.yaml --plot --out '" + plain + "'").exit_code, 0);
  EXPECT_TRUE(ReadFile(plain + "/constraints.png").empty());
}

}  // namespace
}  // namespace apps_test
