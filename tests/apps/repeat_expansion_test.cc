// Repeated entries in problem files (apps/repeat_expansion.h): the chain files written with
// repeats read into exactly the model their written-out predecessors described, an error in a
// generated entry names the template and its index, --set of the range parameter works, and the
// syntax's corners (nesting, list items, empty ranges, collisions, malformed clauses).
#include "apps/repeat_expansion.h"

#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "apps/problem_file.h"
#include "common/input_error.h"
#include "tests/apps/run_dmoc.h"

namespace apps {
namespace {

using apps_test::SourcePath;

std::string ChainFile(int n) { return SourcePath("problems/ch-" + std::to_string(n) + ".yaml"); }
std::string WrittenOutChain(int n) {
  return SourcePath("tests/apps/data/chains_written_out/ch-" + std::to_string(n) + ".yaml");
}

// The message of the InputError that reading `yaml` (as file "x.yaml") throws, "" if none.
std::string ErrorOf(const std::string& yaml, const std::vector<std::string>& overrides = {}) {
  try {
    ExpandAndParse(YAML::Load(yaml), "x.yaml", overrides, ParseProblem);
  } catch (const common::InputError& e) {
    return e.what();
  }
  return "";
}

YAML::Node Expanded(const std::string& yaml) {
  return RepeatExpansion(YAML::Load(yaml), "x.yaml").tree();
}

// Bit-for-bit: the same expressions must give the same numbers.
void ExpectSameModel(const ProblemSpec& a, const ProblemSpec& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.description, b.description);
  ASSERT_EQ(a.bodies.size(), b.bodies.size());
  for (size_t k = 0; k < a.bodies.size(); ++k) {
    const BodySpec &x = a.bodies[k], &y = b.bodies[k];
    EXPECT_EQ(x.name, y.name);
    EXPECT_EQ(x.path, y.path);
    EXPECT_EQ(x.mass, y.mass) << x.name;
    EXPECT_EQ(x.inertia, y.inertia) << x.name;
    EXPECT_EQ(x.position, y.position) << x.name;
    EXPECT_EQ(x.angle, y.angle) << x.name;
    EXPECT_EQ(x.velocity, y.velocity) << x.name;
    EXPECT_EQ(x.angular_velocity, y.angular_velocity) << x.name;
  }
  ASSERT_EQ(a.joints.size(), b.joints.size());
  for (size_t k = 0; k < a.joints.size(); ++k) {
    const JointSpec &x = a.joints[k], &y = b.joints[k];
    EXPECT_EQ(x.name, y.name);
    EXPECT_EQ(x.type, y.type) << x.name;
    EXPECT_EQ(x.body, y.body) << x.name;
    EXPECT_EQ(x.other, y.other) << x.name;
    EXPECT_EQ(x.point, y.point) << x.name;
    EXPECT_EQ(x.other_point, y.other_point) << x.name;
    EXPECT_EQ(x.axis, y.axis) << x.name;
  }
  ASSERT_EQ(a.inputs.size(), b.inputs.size());
  for (size_t k = 0; k < a.inputs.size(); ++k) {
    EXPECT_EQ(a.inputs[k].name, b.inputs[k].name);
    EXPECT_EQ(a.inputs[k].kind, b.inputs[k].kind);
    EXPECT_EQ(a.inputs[k].body, b.inputs[k].body);
    EXPECT_EQ(a.inputs[k].reaction_body, b.inputs[k].reaction_body);
  }
  EXPECT_EQ(a.initial_state.hold, b.initial_state.hold);
  auto same_terms = [](const std::vector<CostTermSpec>& x, const std::vector<CostTermSpec>& y) {
    ASSERT_EQ(x.size(), y.size());
    for (size_t k = 0; k < x.size(); ++k) {
      EXPECT_EQ(x[k].kind, y[k].kind);
      EXPECT_EQ(x[k].names, y[k].names);
      EXPECT_EQ(x[k].weights, y[k].weights);
      EXPECT_EQ(x[k].targets, y[k].targets);
    }
  };
  same_terms(a.running_cost, b.running_cost);
  same_terms(a.terminal_cost, b.terminal_cost);
  EXPECT_EQ(a.t0, b.t0);
  EXPECT_EQ(a.tf, b.tf);
  EXPECT_EQ(a.control.intervals, b.control.intervals);
  EXPECT_EQ(a.control.initial_coefficients, b.control.initial_coefficients);
  EXPECT_EQ(a.reference_model, b.reference_model);
}

TEST(RepeatExpansion, EveryChainFileReadsIntoItsWrittenOutModel) {
  for (int n : {2, 4, 8, 16, 32, 64}) {
    SCOPED_TRACE("CH-" + std::to_string(n));
    const ProblemSpec repeated = ReadProblemFile(ChainFile(n), {});
    const ProblemSpec written = ReadProblemFile(WrittenOutChain(n), {});
    ExpectSameModel(repeated, written);
    EXPECT_EQ(repeated.bodies.size(), static_cast<size_t>(n));
    // The parameters are the old ones plus N.
    auto parameters = repeated.parameters;
    ASSERT_FALSE(parameters.empty());
    EXPECT_EQ(parameters.front(), std::make_pair(std::string("N"), static_cast<double>(n)));
    parameters.erase(parameters.begin());
    EXPECT_EQ(parameters, written.parameters);
  }
}

TEST(RepeatExpansion, OneSimulationOfARepeatedChainGivesTheWrittenOutJ) {
  for (int n : {4, 64}) {
    const std::string dir = apps_test::MakeTempDir();
    const apps_test::RunResult a =
        apps_test::RunDmoc("simulate " + ChainFile(n) + " --out " + dir + "/repeated");
    const apps_test::RunResult b =
        apps_test::RunDmoc("simulate " + WrittenOutChain(n) + " --out " + dir + "/written");
    ASSERT_EQ(a.exit_code, 0) << a.err;
    ASSERT_EQ(b.exit_code, 0) << b.err;
    const auto ja = nlohmann::json::parse(apps_test::ReadFile(dir + "/repeated/summary.json"));
    const auto jb = nlohmann::json::parse(apps_test::ReadFile(dir + "/written/summary.json"));
    EXPECT_EQ(ja["J"].get<double>(), jb["J"].get<double>()) << "CH-" << n;
    EXPECT_GT(ja["J"].get<double>(), 0.0);
  }
}

TEST(RepeatExpansion, SettingNChangesTheChainLength) {
  const ProblemSpec eight = ReadProblemFile(ChainFile(4), {"parameters.N=8"});
  ProblemSpec reference = ReadProblemFile(ChainFile(8), {});
  reference.name = eight.name;  // the file's own name stays
  ExpectSameModel(eight, reference);
  const ProblemSpec one = ReadProblemFile(ChainFile(4), {"parameters.N=1"});
  EXPECT_EQ(one.bodies.size(), 1u);
  EXPECT_EQ(one.joints.size(), 1u);  // joint1 only: 2..1 is empty
  EXPECT_EQ(one.initial_state.hold, (std::vector<std::string>{"link1.theta", "link1.omega"}));
}

TEST(RepeatExpansion, AnOverrideMayNameAGeneratedEntry) {
  const ProblemSpec s = ReadProblemFile(ChainFile(4), {"bodies.link3.mass=2", "parameters.N=5"});
  ASSERT_EQ(s.bodies.size(), 5u);
  EXPECT_EQ(s.bodies[2].mass, 2.0);
  EXPECT_EQ(s.bodies[4].mass, 1.0);
}

TEST(RepeatExpansion, AnErrorInAGeneratedEntryNamesTheTemplateAndTheIndex) {
  try {
    ReadProblemFile(ChainFile(8), {"bodies.link7.mass=-1"});
    FAIL() << "no error";
  } catch (const common::InputError& e) {
    EXPECT_EQ(e.where(), ChainFile(8) + ": bodies.link$i (i = 7): mass");
    EXPECT_NE(std::string(e.what()).find("must be positive"), std::string::npos) << e.what();
  }
  const std::string base = R"(
parameters: {N: 3, m: 1}
bodies:
  b$i for i in 1..N: {mass: m*(i - 2), inertia: 1}
inputs: {u: {type: torque, body: b1}}
horizon: {t0: 0, tf: 1}
)";
  // The template itself is wrong for i = 1 and i = 2 ('i' is not a name in expressions: only
  // $i is substituted), so the first instance is named.
  EXPECT_NE(ErrorOf(base).find("x.yaml: bodies.b$i (i = 1): mass: "), std::string::npos)
      << ErrorOf(base);
  // An item after a repeat in a list: named by its place in the list as written.
  const std::string list = R"(
parameters: {N: 2}
bodies: {b$i for i in 1..N: {mass: 1, inertia: 1}}
inputs: {u: {type: torque, body: b1}}
initial_state: {hold: [b$i.theta for i in 1..N, b1.bogus]}
horizon: {t0: 0, tf: 1}
)";
  EXPECT_NE(ErrorOf(list).find("x.yaml: initial_state.hold.1: unknown"), std::string::npos)
      << ErrorOf(list);
  const std::string unknown = R"(
parameters: {N: 2}
bodies: {a: {mass: 1, inertia: 1}}
inputs: {u: {type: torque, body: a}}
initial_state: {hold: [a.theta, c$i.x for i in 1..N]}
horizon: {t0: 0, tf: 1}
)";
  EXPECT_NE(ErrorOf(unknown).find("x.yaml: initial_state.hold.1 (i = 1): unknown"),
            std::string::npos)
      << ErrorOf(unknown);
}

TEST(RepeatExpansion, TheCommandLineReportsAGeneratedEntryWithExitCode2) {
  const apps_test::RunResult r =
      apps_test::RunDmoc("check problems/ch-4.yaml --set bodies.link2.inertia=0");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("problems/ch-4.yaml: bodies.link$i (i = 2): inertia: must be positive"),
            std::string::npos)
      << r.err;
}

TEST(RepeatExpansion, SubstitutesIndicesAndParametersInKeysAndValues) {
  const YAML::Node t = Expanded(R"(
parameters: {N: 3}
bodies:
  link$i for i in 1..N: {mass: $(2*i-1)*m, note: "${i + N} $$"}
list: [a, x$i for i in 2..N, z]
)");
  ASSERT_EQ(t["bodies"].size(), 3u);
  EXPECT_EQ(t["bodies"]["link1"]["mass"].Scalar(), "1*m");
  EXPECT_EQ(t["bodies"]["link3"]["mass"].Scalar(), "5*m");
  EXPECT_EQ(t["bodies"]["link2"]["note"].Scalar(), "5 $");
  ASSERT_EQ(t["list"].size(), 4u);
  EXPECT_EQ(t["list"][1].Scalar(), "x2");
  EXPECT_EQ(t["list"][3].Scalar(), "z");
  EXPECT_EQ(t["parameters"]["N"].Scalar(), "3");
}

TEST(RepeatExpansion, NestsAndRepeatsListItemsThatAreMaps) {
  const YAML::Node t = Expanded(R"(
grid:
  p$(i)_$j for i in 1..2 for j in 1..i: $i$j
terms:
  - for k in 1..3: {type: position, coordinates: [b$k.x], weight: $k}
outer:
  o$i for i in 1..2:
    inner$j for j in i..2: [v$(i*10+j)]
)");
  const YAML::Node g = t["grid"];
  ASSERT_EQ(g.size(), 3u);  // (1,1), (2,1), (2,2)
  EXPECT_EQ(g["p1_1"].Scalar(), "11");
  EXPECT_EQ(g["p2_2"].Scalar(), "22");
  EXPECT_FALSE(g["p1_2"]);
  ASSERT_EQ(t["terms"].size(), 3u);
  EXPECT_EQ(t["terms"][2]["coordinates"][0].Scalar(), "b3.x");
  EXPECT_EQ(t["terms"][2]["weight"].Scalar(), "3");
  EXPECT_EQ(t["outer"]["o1"].size(), 2u);
  EXPECT_EQ(t["outer"]["o2"].size(), 1u);
  EXPECT_EQ(t["outer"]["o2"]["inner2"][0].Scalar(), "v22");
}

TEST(RepeatExpansion, MalformedRepeatsAreErrorsNamingTheTemplate) {
  auto error = [](const std::string& yaml) {
    try {
      Expanded(yaml);
    } catch (const common::InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error("a: {b$i for i from 1 to 3: 1}").find("x.yaml: a.b$i for i from 1 to 3: "),
            std::string::npos);
  EXPECT_NE(error("parameters: {N: 2.5}\na: {b$i for i in 1..N: 1}").find("must be an integer"),
            std::string::npos);
  EXPECT_NE(error("a: {b$i for i in 1..M: 1}").find("unknown name 'M'"), std::string::npos)
      << error("a: {b$i for i in 1..M: 1}");
  EXPECT_NE(error("a: {b1: 0, b$i for i in 1..2: 1}").find("a.b$i (i = 1): generates the key 'b1'"),
            std::string::npos)
      << error("a: {b1: 0, b$i for i in 1..2: 1}");
  EXPECT_NE(error("parameters: {i: 1}\na: {b$i for i in 1..2: 1}").find("also a parameter"),
            std::string::npos);
  EXPECT_NE(error("a: {b$i for i in 1..2: {c$i for i in 1..2: 1}}").find("already in use"),
            std::string::npos);
  EXPECT_NE(error("a: {b$(i for i in 1..2: 1}").find("no ')' closes"), std::string::npos);
  EXPECT_NE(error("a: [cost $]").find("'$' must be followed by"), std::string::npos);
  EXPECT_NE(error("a: [$i]").find("unknown name 'i'"), std::string::npos) << error("a: [$i]");
  EXPECT_NE(error("parameters: {N: 1e9}\na: {b$i for i in 1..N: 1}").find("more than 100000"),
            std::string::npos);
  EXPECT_TRUE(Expanded("a: {b$i for i in 3..2: 1}")["a"].size() == 0);
}

TEST(RepeatExpansion, AFileWithoutRepeatsIsUnchanged) {
  const ProblemSpec plain = ReadProblemFile(SourcePath("problems/pd-2b.yaml"), {});
  ProblemSpec direct =
      ParseProblem(LoadYamlFile(SourcePath("problems/pd-2b.yaml")), SourcePath("problems/pd-2b.yaml"));
  ExpectSameModel(plain, direct);
}

}  // namespace
}  // namespace apps
