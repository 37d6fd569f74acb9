// Design files (apps/design_file.h) and `dmoc design`: the shipped ds-1.yaml and ds-5.yaml give
// the same values and adjoint gradients as the problems built in code (design/catalogue.h); the
// command writes summary.json and analyses.csv; bad input is one line, exit 2, nothing written.
#include <filesystem>

#include <cairo.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "apps/design_file.h"
#include "apps/expression.h"
#include "common/input_error.h"
#include "design/catalogue.h"
#include "design/design_evaluation.h"
#include "tests/apps/run_dmoc.h"

namespace apps {
namespace {

using apps_test::RunDmoc;
using apps_test::SourcePath;

// Values and gradients of every functional of two problems agree at design b.
void ExpectSameProblem(const design::DesignProblem& file, const design::DesignProblem& code,
                       const Eigen::VectorXd& b) {
  ASSERT_EQ(file.constraints.size(), code.constraints.size());
  design::DesignEvaluation ef(file.mechanism, file.grid, b, file.analysis);
  design::DesignEvaluation ec(code.mechanism, code.grid, b, code.analysis);
  auto close = [](const Eigen::VectorXd& x, const Eigen::VectorXd& y) {
    return (x - y).cwiseAbs().maxCoeff() <= 1e-11 * std::max(1.0, y.cwiseAbs().maxCoeff());
  };
  EXPECT_NEAR(ef.Value(file.cost), ec.Value(code.cost), 1e-11 * std::abs(ec.Value(code.cost)));
  EXPECT_TRUE(close(ef.Gradient(file.cost), ec.Gradient(code.cost)));
  for (size_t c = 0; c < code.constraints.size(); ++c) {
    const design::Functional& ff = file.constraints[c].functional;
    const design::Functional& fc = code.constraints[c].functional;
    EXPECT_EQ(ff.name(), fc.name());
    if (fc.kind() == design::FunctionalKind::kGridPoint) {
      EXPECT_TRUE(close(ef.PointValues(ff), ec.PointValues(fc))) << fc.name();
      for (int j : {0, 7, 18})
        EXPECT_TRUE(close(ef.PointGradient(ff, j), ec.PointGradient(fc, j))) << fc.name() << j;
    } else {
      EXPECT_NEAR(ef.Value(ff), ec.Value(fc), 1e-11 * std::max(1.0, std::abs(ec.Value(fc)))) << fc.name();
      EXPECT_TRUE(close(ef.Gradient(ff), ec.Gradient(fc))) << fc.name();
    }
  }
}

TEST(DesignFileTest, Ds1FileIsTheCatalogueProblem) {
  const design::DesignProblem file = ReadDesignFile(SourcePath("problems/ds-1.yaml"));
  const design::DesignProblem code = design::Ds1Problem();
  EXPECT_EQ(file.variable_names, code.variable_names);
  EXPECT_EQ(file.start, code.start);
  EXPECT_EQ(file.lower, code.lower);
  EXPECT_EQ(file.upper, code.upper);
  Eigen::VectorXd b(9);
  b << 3.3, 11.5, 12.6, 0.05, -0.1, -15.9, 5.6, 0.35, 0.4;
  ExpectSameProblem(file, code, file.start);
  ExpectSameProblem(file, code, b);
}

TEST(DesignFileTest, Ds5FileIsTheCatalogueProblem) {
  const design::DesignProblem file = ReadDesignFile(SourcePath("problems/ds-5.yaml"));
  const design::DesignProblem code = design::Ds5Problem(72);
  EXPECT_EQ(file.scale, code.scale);
  ExpectSameProblem(file, code, Eigen::Vector3d(0.3, 0.0, 0.0));
  ExpectSameProblem(file, code, Eigen::Vector3d(0.8, -0.03, 0.05));
}

TEST(DesignFileTest, DesignCommandWritesSummaryAndAnalyses) {
  const std::string dir = apps_test::MakeTempDir() + "/ds1";
  const auto r = RunDmoc("design problems/ds-1.yaml --quiet --out '" + dir + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json s = nlohmann::json::parse(apps_test::ReadFile(dir + "/summary.json"));
  EXPECT_TRUE(s["converged"].get<bool>());
  EXPECT_LE(s["cost"].get<double>(), 0.0019);
  EXPECT_EQ(s["design"].size(), 9u);
  EXPECT_EQ(s["constraints"].size(), 2u * 19 + 4);
  EXPECT_GT(s["active"].size(), 0u);
  EXPECT_GT(s["analyses"].get<int>(), s["iterations"].get<int>());
  const std::string csv = apps_test::ReadFile(dir + "/analyses.csv");
  EXPECT_EQ(apps_test::CountLines(csv), 20);
  EXPECT_EQ(csv.rfind("alpha,crank.x,crank.y,crank.theta,", 0), 0u);
  EXPECT_NE(csv.find(",P.x,P.y,deviation_above,deviation_below\n"), std::string::npos);
}

TEST(DesignFileTest, CheckGradientComparesEveryFunctional) {
  for (const char* file : {"problems/ds-1.yaml", "problems/ds-5.yaml"}) {
    const auto r = RunDmoc(std::string("check ") + file + " --gradient");
    EXPECT_EQ(r.exit_code, 0) << file << ": " << r.out << r.err;
    EXPECT_NE(r.out.find("gradient check: largest relative difference"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("(within 1e-05)"), std::string::npos) << r.out;
  }
  const auto r = RunDmoc("check problems/ds-1.yaml");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("deviation_above      <= 0  max over the grid"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("gradient check"), std::string::npos);
}

struct BadCase {
  std::string set;
  std::string message;
};

TEST(DesignFileTest, BadInputIsOneLineExitTwoNothingWritten) {
  const std::vector<BadCase> cases = {
      {"design.variables.b2.start=2", "cannot assemble at alpha = -0.349066"},
      {"design.variables.b1.start=0.5", "design.variables.b1: start 0.5 outside its bounds [1, inf]"},
      {"design.drivers.extra={body_i: rocker}", "over-constrained by 1"},
      {"design.variables.b10={start: 1}", "design.variables.b10: nothing depends on this design variable"},
      {"design.joints.O4.point_j=[base*cos(b4), b6 + bse]", "design.joints.O4.point_j.1"},
      {"design.constraints.travel.sum=Q.x", "unknown name 'Q.x'"},
  };
  for (const BadCase& c : cases) {
    const std::string dir = apps_test::MakeTempDir() + "/out";
    const auto r = RunDmoc("design problems/ds-1.yaml --quiet --out '" + dir + "' --set '" + c.set + "'");
    EXPECT_EQ(r.exit_code, 2) << c.set << ": " << r.err;
    EXPECT_EQ(apps_test::CountLines(r.err), 1) << c.set << ": " << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << c.set << ": " << r.err;
    EXPECT_NE(r.err.find("ds-1.yaml"), std::string::npos) << c.set << ": " << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir)) << c.set;
  }
}

TEST(DesignFileTest, DriversLeavingAFreedomAreReported) {
  const std::string dir = apps_test::MakeTempDir();
  std::string text = apps_test::ReadFile(SourcePath("problems/ds-1.yaml"));
  // Without the base pivot O4 the drivers leave two degrees of freedom.
  const size_t at = text.find("    O4: {");
  const size_t end = text.find("  drivers:");
  text.erase(at, end - at);
  apps_test::WriteFile(dir + "/free.yaml", text);
  const auto r = RunDmoc("design '" + dir + "/free.yaml' --quiet --out '" + dir + "/out'");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("leave 2 degree(s) of freedom"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir + "/out"));
}

// A PNG cairo can read back, of the size the figure was drawn at.
void ExpectPng(const std::string& path, int width) {
  cairo_surface_t* image = cairo_image_surface_create_from_png(path.c_str());
  EXPECT_EQ(cairo_surface_status(image), CAIRO_STATUS_SUCCESS) << path;
  EXPECT_EQ(cairo_image_surface_get_width(image), width) << path;
  cairo_surface_destroy(image);
}

TEST(DesignFileTest, PlotWritesTheMechanismConstraintsAndForces) {
  const std::string dir = apps_test::MakeTempDir() + "/ds1";
  const auto r = RunDmoc("design problems/ds-1.yaml --method ipopt --plot --out '" + dir + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  ExpectPng(dir + "/mechanism.png", 1000);
  ExpectPng(dir + "/constraints.png", 900);
  ExpectPng(dir + "/forces.png", 2 * 640);
  EXPECT_NE(r.out.find("wrote " + dir + "/mechanism.png"), std::string::npos) << r.out;
}

TEST(DesignFileTest, PlotFormatsAndNoConstraintsFigureWithoutGridConstraints) {
  // DS-5 has integral constraints only; two iterations are enough for the figures (exit 1: not
  // converged, the outputs are still written).
  const std::string dir = apps_test::MakeTempDir() + "/ds5";
  const auto r = RunDmoc("design problems/ds-5.yaml --quiet --max-iterations 2 --plot --format svg"
                         " --out '" + dir + "'");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  const std::string svg = apps_test::ReadFile(dir + "/forces.svg");
  EXPECT_EQ(svg.rfind("<?xml", 0), 0u);
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
  EXPECT_NE(apps_test::ReadFile(dir + "/mechanism.svg").find("</svg>"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(dir + "/constraints.svg"));
}

TEST(DesignFileTest, PlotAndParameterInputErrorsNameTheCulprit) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--plot --format gif", "--format: unknown format 'gif'"},
      {"--format pdf", "--format: needs --plot"},
      {"--plot --set 'design.plot.wanted_path=[[0, 0, 1]]'", "design.plot.wanted_path.0: expected [x, y]"},
      {"--set design.plot.units=imperial", "design.plot.units: expected si or none"},
      {"--set design.parameters.base=bse", "design.parameters.base: 'bse': unknown name"},
  };
  for (const auto& [args, message] : cases) {
    const std::string dir = apps_test::MakeTempDir() + "/out";
    const auto r = RunDmoc("design problems/ds-1.yaml --quiet --out '" + dir + "' " + args);
    EXPECT_EQ(r.exit_code, 2) << args << ": " << r.err;
    EXPECT_EQ(apps_test::CountLines(r.err), 1) << args << ": " << r.err;
    EXPECT_NE(r.err.find(message), std::string::npos) << args << ": " << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir)) << args;
  }
}

TEST(DesignFileTest, SetOverridesAParameter) {
  // The base length as a parameter: 10 in the file; the catalogue's DS-1 at the start design
  // has travel 4.62, a longer base changes it.
  const design::DesignProblem file = ReadDesignFile(SourcePath("problems/ds-1.yaml"));
  const design::DesignProblem longer =
      ReadDesignFile(SourcePath("problems/ds-1.yaml"), {"design.parameters.base=10.5"});
  const design::DesignEvaluation a(file.mechanism, file.grid, file.start, file.analysis);
  const design::DesignEvaluation b(longer.mechanism, longer.grid, longer.start, longer.analysis);
  EXPECT_NE(a.data().joints[3].s_j.x(), b.data().joints[3].s_j.x());
  EXPECT_NEAR(b.data().joints[3].s_j.x(), 10.5, 1e-15);
}

double SummaryCost(const std::string& dir) {
  return nlohmann::json::parse(apps_test::ReadFile(dir + "/summary.json"))["cost"].get<double>();
}

// dmoc reference on a design file: the same problem on the independent four-bar, solved by IPOPT
// with central differences, reaches the design layer's optimum (DS-1 from the file's start: the
// same local optimum as dmoc design --method ipopt; DS-5: the shaking force of both minimisers).
TEST(DesignFileTest, ReferenceSolvesTheSameProblemOnTheIndependentFourBar) {
  const std::string dir = apps_test::MakeTempDir();
  const auto ref = RunDmoc("reference problems/ds-1.yaml --quiet --out '" + dir + "/ref'");
  ASSERT_EQ(ref.exit_code, 0) << ref.err;
  const auto own = RunDmoc("design problems/ds-1.yaml --quiet --method ipopt --out '" + dir + "/own'");
  ASSERT_EQ(own.exit_code, 0) << own.err;
  EXPECT_NEAR(SummaryCost(dir + "/ref"), SummaryCost(dir + "/own"), 1e-6 * SummaryCost(dir + "/own"));
  const auto ds5 = RunDmoc("reference problems/ds-5.yaml --quiet --out '" + dir + "/ds5'");
  ASSERT_EQ(ds5.exit_code, 0) << ds5.err;
  EXPECT_NEAR(SummaryCost(dir + "/ds5"), 1.322117, 1e-6);
}

TEST(DesignFileTest, ReferenceRefusesAProblemItDoesNotModel) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"problems/ds-1.yaml --set design.parameters.base=11",
       "ds-1.yaml: design: deviation_above[0] is"},
      {"problems/ds-1.yaml --set design.name=other", "ds-1.yaml: design.name: no independent reference"},
  };
  for (const auto& [args, message] : cases) {
    const std::string dir = apps_test::MakeTempDir() + "/out";
    const auto r = RunDmoc("reference " + args + " --quiet --out '" + dir + "'");
    EXPECT_EQ(r.exit_code, 2) << args << ": " << r.err;
    EXPECT_EQ(apps_test::CountLines(r.err), 1) << args << ": " << r.err;
    EXPECT_NE(r.err.find(message), std::string::npos) << args << ": " << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir)) << args;
  }
}

// A compiled expression replays exactly the parser's arithmetic: bitwise the same value and
// derivative as EvaluateExpression, on doubles and duals; the same errors at the same character.
TEST(DesignFileTest, CompiledExpressionsEqualTheParserBitwise) {
  const std::vector<std::string> names{"b1", "b2", "P.y"};
  const double values[3] = {0.7, -1.3, 2.9};
  const design::Dual duals[3] = {{0.7, 1.0}, {-1.3, 0.25}, {2.9, -2.0}};
  auto slot = [&names](const std::string& n) {
    for (size_t k = 0; k < names.size(); ++k)
      if (names[k] == n) return static_cast<int>(k);
    return -1;
  };
  auto list = [&names] { return names; };
  ExpressionScope scope;
  scope.resolve = [&](const std::string& n, double* v) {
    const int k = slot(n);
    if (k >= 0) *v = values[k];
    return k >= 0;
  };
  scope.names = list;
  scope.dotted_names = true;
  DualExpressionScope dual_scope;
  dual_scope.resolve = [&](const std::string& n, design::Dual* v) {
    const int k = slot(n);
    if (k >= 0) *v = duals[k];
    return k >= 0;
  };
  dual_scope.names = list;
  dual_scope.dotted_names = true;
  for (const std::string text :
       {"b1 + b2*P.y - 3/b1", "-b1^2 + sqrt(abs(b2)) * sin(P.y) / cos(b1)",
        "atan2(b2, b1) + exp(-b1) * log(P.y) - tan(b2/7)", "2^b1^0.5 - (b1 - b2) / (P.y + pi)",
        "abs(-b1) * 1e-3 + 4"}) {
    const CompiledExpression c(text, slot, list, true);
    EXPECT_EQ(c.Evaluate(values), EvaluateExpression(text, scope)) << text;
    const design::Dual a = c.Evaluate(duals), b = EvaluateExpression(text, dual_scope);
    EXPECT_EQ(a.v, b.v) << text;
    EXPECT_EQ(a.d, b.d) << text;
  }
  for (const std::string text : {"b1 + Py", "sqrt(b1", "b1 b2", "sin b1"}) {
    std::string compiled, parsed;
    try {
      CompiledExpression(text, slot, list, true);
    } catch (const ExpressionError& e) {
      compiled = std::to_string(e.position()) + e.what();
    }
    try {
      EvaluateExpression(text, scope);
    } catch (const ExpressionError& e) {
      parsed = std::to_string(e.position()) + e.what();
    }
    EXPECT_FALSE(compiled.empty()) << text;
    EXPECT_EQ(compiled, parsed) << text;
  }
}

}  // namespace
}  // namespace apps
