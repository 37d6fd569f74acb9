// The problem-file layer without the binary: expressions, --set, and every catalogue file
// against the same model built in code (testing/catalogue_models.h).
#include <cmath>

#include <gtest/gtest.h>

#include "apps/expression.h"
#include "apps/loaded_problem.h"
#include "apps/model_builder.h"
#include "apps/overrides.h"
#include "apps/problem_file.h"
#include "apps/suggest.h"
#include "testing/catalogue_models.h"
#include "dae/consistent_state.h"
#include "common/input_error.h"
#include "ocp/problem/control_parameterization.h"

namespace apps {
namespace {

constexpr double kExact = 1e-15;      // plain arithmetic
constexpr double kGeometry = 1e-12;   // positions from expressions vs the same in code

double Eval(const std::string& text) {
  ExpressionScope scope;
  scope.resolve = [](const std::string& name, double* v) {
    if (name == "a") *v = 2.0;
    return name == "a";
  };
  scope.names = []() { return std::vector<std::string>{"a"}; };
  return EvaluateExpression(text, scope);
}

TEST(Expression, PrecedenceAndAssociativity) {
  EXPECT_NEAR(Eval("1 + 2 * 3"), 7.0, kExact);
  EXPECT_NEAR(Eval("(1 + 2) * 3"), 9.0, kExact);
  EXPECT_NEAR(Eval("2^3^2"), 512.0, kExact);
  EXPECT_NEAR(Eval("-2^2"), -4.0, kExact);
  EXPECT_NEAR(Eval("2^-1"), 0.5, kExact);
  EXPECT_NEAR(Eval("8 / 4 / 2"), 1.0, kExact);
  EXPECT_NEAR(Eval("1 - 2 - 3"), -4.0, kExact);
  EXPECT_NEAR(Eval("a*a^2/3"), 8.0 / 3.0, kExact);
  EXPECT_NEAR(Eval("1.5e-3 * 2E+2"), 0.3, kExact);
  EXPECT_NEAR(Eval(".5"), 0.5, kExact);
}

TEST(Expression, Functions) {
  EXPECT_NEAR(Eval("sqrt(16) + abs(-2)"), 6.0, kExact);
  EXPECT_NEAR(Eval("cos(pi) + sin(pi/2)"), 0.0, kExact);
  EXPECT_NEAR(Eval("atan2(1, 1)"), M_PI / 4, kExact);
  EXPECT_NEAR(Eval("exp(log(3))"), 3.0, 4 * kExact);
  EXPECT_NEAR(Eval("tan(0.3)"), std::tan(0.3), kExact);
}

TEST(Expression, ErrorsCarryThePosition) {
  try {
    Eval("1 + b");
    FAIL();
  } catch (const ExpressionError& e) {
    EXPECT_EQ(e.position(), 5u);
    EXPECT_NE(std::string(e.what()).find("unknown name 'b'"), std::string::npos);
  }
  for (const char* bad : {"", "1 +", "(1", "1 2", "2a", "sin 1", "foo(1)", "atan2(1)", "1 $"}) {
    EXPECT_THROW(Eval(bad), ExpressionError) << bad;
  }
}

TEST(Suggest, NearMissesOnly) {
  EXPECT_EQ(EditDistance("rdo", "rod"), 1);
  EXPECT_EQ(EditDistance("mass", "mas"), 1);
  EXPECT_EQ(DidYouMean("inertai", {"mass", "inertia"}), " (did you mean 'inertia'?)");
  EXPECT_EQ(DidYouMean("zzz", {"mass", "inertia"}), "");
}

TEST(Overrides, ScalarsListsAndDottedKeys) {
  YAML::Node root = YAML::Load(
      "a: {b: 1, c: [1, 2]}\n"
      "target: {rod.x: 1, rod.y: 2}\n");
  ApplyOverride(root, "a.b=5", "f.yaml");
  ApplyOverride(root, "a.c.1=7", "f.yaml");
  ApplyOverride(root, "target.rod.y=-3", "f.yaml");
  ApplyOverride(root, "a.d=[1, 2, 3]", "f.yaml");
  EXPECT_EQ(root["a"]["b"].as<double>(), 5.0);
  EXPECT_EQ(root["a"]["c"][1].as<double>(), 7.0);
  EXPECT_EQ(root["a"]["c"][0].as<double>(), 1.0);  // the rest of the list untouched
  EXPECT_EQ(root["target"]["rod.y"].as<double>(), -3.0);
  EXPECT_EQ(root["target"]["rod.x"].as<double>(), 1.0);
  EXPECT_EQ(root["a"]["d"].size(), 3u);
  EXPECT_THROW(ApplyOverride(root, "x.y=1", "f.yaml"), common::InputError);
  EXPECT_THROW(ApplyOverride(root, "a.c.5=1", "f.yaml"), common::InputError);
  EXPECT_THROW(ApplyOverride(root, "a.b.c=1", "f.yaml"), common::InputError);
}

TEST(Overrides, AParameterTheFileLacksIsAnError) {
  YAML::Node root = YAML::Load("parameters: {m: 1, l: 2}\nsolver: {}\n");
  try {
    ApplyOverride(root, "parameters.mm=5", "f.yaml");
    ADD_FAILURE() << "a new parameter was added";
  } catch (const common::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no parameter 'mm' in the file (did you mean 'm'?)"),
              std::string::npos) << e.what();
  }
  EXPECT_FALSE(root["parameters"]["mm"]);
  ApplyOverride(root, "parameters.m=5", "f.yaml");  // an existing one changes
  EXPECT_EQ(root["parameters"]["m"].as<double>(), 5.0);
  ApplyOverride(root, "solver.max_iterations=5", "f.yaml");  // an optional key elsewhere: the parser judges
  EXPECT_EQ(root["solver"]["max_iterations"].as<int>(), 5);
}

TEST(Overrides, HugeOrMissingIndexNamesThePath) {
  YAML::Node root = YAML::Load("a: {c: [1, 2], e: []}\n");
  for (const char* bad : {"a.c.99999999999999999999999=1", "a.c.18446744073709551616=1",
                          "a.c.2=1"}) {
    try {
      ApplyOverride(root, bad, "f.yaml");
      ADD_FAILURE() << bad;
    } catch (const common::InputError& e) {
      EXPECT_NE(std::string(e.what()).find("'a.c' is a list of 2 items: expected an index 0..1"),
                std::string::npos) << e.what();
    }
  }
  try {
    ApplyOverride(root, "a.e.0=1", "f.yaml");
    ADD_FAILURE() << "index into an empty list";
  } catch (const common::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'a.e' is an empty list"), std::string::npos) << e.what();
  }
}

TEST(ProblemFile, UnusedParametersAreReportedOnce) {
  const std::string file = std::string(DMOC_SOURCE_DIR) + "/problems/pd-2b.yaml";
  EXPECT_TRUE(ReadProblemFile(file, {}).unused_parameters.empty());
  YAML::Node root = LoadYamlFile(file);
  root["parameters"]["spare"] = "2*m";     // uses m, but nothing uses it
  root["parameters"]["via"] = "3";         // used through a used parameter: no warning
  root["parameters"]["m2"] = "via*m";
  root["bodies"]["rod"]["mass"] = "m2 / via";
  const ProblemSpec s = ParseProblem(root, "f.yaml");
  EXPECT_EQ(s.unused_parameters, std::vector<std::string>{"spare"});
}

TEST(ProblemFile, ShippedFilesUseEveryParameter) {
  for (const char* id : {"pd-2a", "pd-2b", "mp-3a", "mp-3b", "sm-1a", "sm-1b", "sm-1c", "ch-2",
                         "ch-4", "ch-8", "ch-16", "ch-32", "ch-64"}) {
    const ProblemSpec s =
        ReadProblemFile(std::string(DMOC_SOURCE_DIR) + "/problems/" + id + ".yaml", {});
    EXPECT_TRUE(s.unused_parameters.empty()) << id << ": " << s.unused_parameters.front();
  }
}

TEST(ProblemFile, NameMustBeOnePathComponent) {
  const std::string file = std::string(DMOC_SOURCE_DIR) + "/problems/pd-2b.yaml";
  EXPECT_EQ(ReadProblemFile(file, {"name=pd-2b_v2"}).name, "pd-2b_v2");
  for (const char* bad : {"name=../x", "name=a/b", "name=.hidden", "name=/abs", "name='a b'"}) {
    try {
      ReadProblemFile(file, {bad});
      ADD_FAILURE() << bad << " accepted";
    } catch (const common::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(": name: '"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("is not a valid problem name"), std::string::npos)
          << e.what();
    }
  }
}

TEST(ProblemFile, SetOnAParameterPropagates) {
  const std::string file = std::string(DMOC_SOURCE_DIR) + "/problems/pd-2b.yaml";
  const ProblemSpec base = ReadProblemFile(file, {});
  const ProblemSpec heavy = ReadProblemFile(file, {"parameters.m=5", "horizon.tf=1.5"});
  EXPECT_NEAR(base.bodies[0].mass, 10.0, kExact);
  EXPECT_NEAR(heavy.bodies[0].mass, 5.0, kExact);
  EXPECT_NEAR(heavy.bodies[0].inertia, 5.0 / 3.0, kExact);
  EXPECT_NEAR(heavy.tf, 1.5, kExact);
  const ProblemSpec direct = ReadProblemFile(file, {"bodies.rod.mass=7"});
  EXPECT_NEAR(direct.bodies[0].mass, 7.0, kExact);
  EXPECT_NEAR(direct.bodies[0].inertia, 10.0 / 3.0, kExact);  // still from m
}

TEST(ProblemFile, TimeDependentInitialGuessIsSampledOnTheGrid) {
  const std::string file = std::string(DMOC_SOURCE_DIR) + "/problems/pd-2b.yaml";
  const ProblemSpec s = ReadProblemFile(
      file, {"control.initial_guess.u=3*t", "control.intervals=4",
             "control.parameterization=piecewise_linear"});
  ASSERT_EQ(s.control.initial_coefficients.size(), 5);  // piecewise linear: N + 1 nodes
  for (int k = 0; k <= 4; ++k) EXPECT_NEAR(s.control.initial_coefficients[k], 0.75 * k, kExact);
}

TEST(ProblemFile, SweepAndContinuationOptions) {
  const std::string file = std::string(DMOC_SOURCE_DIR) + "/problems/pd-2b.yaml";
  const ProblemSpec defaults = ReadProblemFile(file, {});
  const ocp::SolverOptions d;
  EXPECT_EQ(defaults.solver.options.mesh_continuation_intervals, d.mesh_continuation_intervals);
  EXPECT_EQ(defaults.solver.options.accuracy_continuation, d.accuracy_continuation);
  const ProblemSpec s = ReadProblemFile(
      file, {"solver.sweep_anderson_memory=3", "solver.sweep_adaptive_relaxation=false",
             "solver.mesh_continuation_intervals=0", "solver.accuracy_continuation=false",
             "solver.continuation_rtol=1e-6", "solver.continuation_gradient_tolerance=1e-2",
             "solver.mesh_continuation_gradient_tolerance=1e-3"});
  const ocp::SolverOptions& o = s.solver.options;
  EXPECT_EQ(o.sweep_anderson_memory, 3);
  EXPECT_FALSE(o.sweep_adaptive_relaxation);
  EXPECT_EQ(o.mesh_continuation_intervals, 0);
  EXPECT_FALSE(o.accuracy_continuation);
  EXPECT_DOUBLE_EQ(o.continuation_rtol, 1e-6);
  EXPECT_DOUBLE_EQ(o.continuation_gradient_tolerance, 1e-2);
  EXPECT_DOUBLE_EQ(o.mesh_continuation_gradient_tolerance, 1e-3);
  try {
    ReadProblemFile(file, {"solver.mesh_continuation_interval=0"});
    ADD_FAILURE() << "a misspelt continuation key was accepted";
  } catch (const common::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("mesh_continuation_intervals"), std::string::npos) << e.what();
  }
}

TEST(ProblemFile, GaussNewtonInterval) {
  const std::string file = std::string(DMOC_SOURCE_DIR) + "/problems/pd-2b.yaml";
  EXPECT_EQ(ReadProblemFile(file, {}).solver.options.gauss_newton_interval, 0);
  EXPECT_EQ(ReadProblemFile(file, {"solver.gauss_newton_interval=3"})
                .solver.options.gauss_newton_interval,
            3);
  EXPECT_THROW(ReadProblemFile(file, {"solver.gauss_newton_interval=-1"}), common::InputError);
}

TEST(ProblemFile, CubicSplineGuessReproducesTheExpression) {
  const std::string file = std::string(DMOC_SOURCE_DIR) + "/problems/pd-2b.yaml";
  const ProblemSpec s = ReadProblemFile(
      file, {"control.parameterization=cubic_spline", "control.initial_guess.u=3*t^2-t",
             "control.intervals=4"});
  ASSERT_EQ(s.control.kind, ocp::ControlKind::kCubicSpline);
  const ocp::ControlParameterization param(s.control.kind, 1, s.t0, s.tf, 4);
  ASSERT_EQ(s.control.initial_coefficients.size(), param.num_parameters());  // N + 3
  const std::vector<double> times = {0.0, 0.1, 0.37, 0.5, 0.9, 1.0};
  const Eigen::MatrixXd u = param.Sample(s.control.initial_coefficients, times);
  for (size_t i = 0; i < times.size(); ++i)
    EXPECT_NEAR(u(0, i), 3 * times[i] * times[i] - times[i], 1e-12) << "t = " << times[i];
}

TEST(ProblemFile, IntegrationAcrossContinuousNodes) {
  // PD-2a's file leaves both keys out (the defaults); PD-2b's sets them for its cubic spline.
  const std::string file = std::string(DMOC_SOURCE_DIR) + "/problems/pd-2a.yaml";
  const dae::IntegratorOptions defaults = ReadProblemFile(file, {}).solver.options.integrator;
  EXPECT_TRUE(defaults.restart_at_continuous_breakpoints);
  EXPECT_EQ(defaults.checkpoint_steps, dae::IntegratorOptions().checkpoint_steps);
  const ProblemSpec s = ReadProblemFile(
      file, {"solver.integrator.restart_at_continuous_nodes=false",
             "solver.integrator.checkpoint_steps=5000"});
  EXPECT_FALSE(s.solver.options.integrator.restart_at_continuous_breakpoints);
  EXPECT_EQ(s.solver.options.integrator.checkpoint_steps, 5000);
  const dae::IntegratorOptions pd2b =
      ReadProblemFile(std::string(DMOC_SOURCE_DIR) + "/problems/pd-2b.yaml", {})
          .solver.options.integrator;
  EXPECT_FALSE(pd2b.restart_at_continuous_breakpoints);
  EXPECT_EQ(pd2b.checkpoint_steps, 1000);
  EXPECT_THROW(ReadProblemFile(file, {"solver.integrator.checkpoint_steps=0"}), common::InputError);
}

TEST(ProblemFile, JsonIsAcceptedToo) {
  const YAML::Node root = YAML::Load(R"({"bodies": {"b": {"mass": 1, "inertia": 2}},
      "inputs": {"u": {"type": "force_x", "body": "b"}}, "horizon": {"tf": 2}})");
  const ProblemSpec s = ParseProblem(root, "x.json");
  EXPECT_EQ(s.name, "x");
  EXPECT_EQ(s.bodies.size(), 1u);
  EXPECT_NEAR(s.tf, 2.0, kExact);
}

// Each catalogue file builds the model testing/catalogue_models.h builds in code: same names, mass
// matrix, input matrix, initial configuration and initial multipliers.
void ExpectSameModel(const std::string& id, const dae::DescriptorModel& expected) {
  SCOPED_TRACE(id);
  const LoadedProblem p =
      LoadProblem(std::string(DMOC_SOURCE_DIR) + "/problems/" + id + ".yaml", {});
  const dae::DescriptorModel& m = *p.model;
  EXPECT_EQ(m.coordinate_names(), expected.coordinate_names());
  EXPECT_EQ(m.multiplier_names(), expected.multiplier_names());
  EXPECT_EQ(m.input_names(), expected.input_names());
  EXPECT_LT((m.mass_diagonal() - expected.mass_diagonal()).cwiseAbs().maxCoeff(), kGeometry);
  EXPECT_LT((Eigen::MatrixXd(m.input_matrix()) - Eigen::MatrixXd(expected.input_matrix()))
                .cwiseAbs().maxCoeff(), kExact);
  EXPECT_LT((m.InitialPositions() - expected.InitialPositions()).cwiseAbs().maxCoeff(), kGeometry);
  EXPECT_LT((m.InitialVelocities() - expected.InitialVelocities()).cwiseAbs().maxCoeff(),
            kGeometry);
  dae::ModelData a = m.CreateData(), b = expected.CreateData();
  Eigen::VectorXd acc_a, acc_b, lambda_a, lambda_b;
  const Eigen::VectorXd u = Eigen::VectorXd::Zero(m.nu());
  dae::SolveAugmentedSystem(m, m.InitialPositions(), m.InitialVelocities(), u, &a, &acc_a,
                            &lambda_a);
  dae::SolveAugmentedSystem(expected, expected.InitialPositions(), expected.InitialVelocities(),
                            u, &b, &acc_b, &lambda_b);
  EXPECT_LT((lambda_a - lambda_b).cwiseAbs().maxCoeff(), 1e-9 * (1 + lambda_b.cwiseAbs().maxCoeff()));
}

TEST(CatalogueFiles, MatchTheModelsBuiltInCode) {
  ExpectSameModel("pd-2a", dae::MakePendulum(10, 1, -0.5236, 1));
  ExpectSameModel("pd-2b", dae::MakePendulum(10, 1, -0.5236, 1));
  ExpectSameModel("mp-3a", dae::MakeTwoLinkArm(1, 0.5, 1, 0.5, -M_PI / 3, -M_PI / 6));
  ExpectSameModel("mp-3b", dae::MakeTwoLinkArm(1, 0.5, 1, 0.5, -M_PI / 3, -M_PI / 6));
  ExpectSameModel("sm-1a", dae::MakeSlidingMasses(10, 20, 5, 10, 1, 2));
  ExpectSameModel("sm-1b", dae::MakeSlidingMasses(10, 20, 5, 10, 1, 2));
  ExpectSameModel("sm-1c", dae::MakeSlidingMasses(0.5, 1, 0.5, 10, 1, 0));
  for (int n : {2, 4, 8, 16, 32, 64}) ExpectSameModel("ch-" + std::to_string(n), dae::MakeChain(n));
}

}  // namespace
}  // namespace apps
