// Every kind of invalid input of issue item 7 through the real binary: one line on stderr that
// names the file, the path in it (or the joint/body) and what is wrong; a non-zero exit code;
// no output files left behind.
#include <dirent.h>

#include <string>

#include <gtest/gtest.h>

#include "tests/apps/run_dmoc.h"

namespace apps_test {
namespace {

const char* const kPendulum = R"(name: pend
parameters: {m: 2, l: 0.5, th: -1}
bodies:
  rod: {mass: m, inertia: m*l^2/3, position: [l*cos(th), l*sin(th)], angle: th}
joints:
  pin: {type: revolute, body: rod, point: [-l, 0], other: ground}
inputs:
  u: {type: torque, body: rod}
initial_state: {hold: [rod.theta]}
horizon: {t0: 0, tf: 0.5}
control: {intervals: 5, initial_guess: {u: 0}}
cost:
  running:
    - {type: control, inputs: [u], weight: 1}
  terminal:
    - {type: position, coordinates: [rod.theta], target: -1.5, weight: 10}
solver: {integrator: {rtol: 1e-6, atol: 1e-8}}
)";

class CliErrors : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = MakeTempDir();
    ASSERT_FALSE(dir_.empty());
    WriteFile(dir_ + "/pend.yaml", kPendulum);
  }
  // Writes the pendulum with `from` replaced by `to` as bad.yaml.
  void WriteVariant(const std::string& from, const std::string& to) {
    std::string text = kPendulum;
    const size_t at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
    WriteFile(dir_ + "/bad.yaml", text);
  }
  // Runs `dmoc simulate FILE --out out ARGS` in the test directory and checks the error
  // contract: the exit code, one line on stderr containing every fragment, no outputs.
  void ExpectError(const std::string& file, const std::string& args,
                   const std::vector<std::string>& fragments, int exit_code = 2) {
    const RunResult r = RunDmoc("simulate " + file + " --out out " + args, dir_);
    EXPECT_EQ(r.exit_code, exit_code) << r.err;
    EXPECT_EQ(CountLines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find("error: " + file + ": "), std::string::npos) << r.err;
    for (const std::string& f : fragments) EXPECT_NE(r.err.find(f), std::string::npos) << r.err;
    EXPECT_TRUE(DirectoryEmptyOrMissing(dir_ + "/out")) << "outputs left behind";
  }
  static bool DirectoryEmptyOrMissing(const std::string& path) {
    DIR* d = ::opendir(path.c_str());
    if (!d) return true;
    int entries = 0;
    while (dirent* e = ::readdir(d)) entries += std::string(e->d_name) != "." &&
                                                std::string(e->d_name) != "..";
    ::closedir(d);
    return entries == 0;
  }
  std::string dir_;
};

TEST_F(CliErrors, TheBaseFileSimulates) {
  const RunResult r = RunDmoc("simulate pend.yaml --out out", dir_);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_FALSE(ReadFile(dir_ + "/out/summary.json").empty());
}

TEST_F(CliErrors, NegativeMass) {
  ExpectError("pend.yaml", "--set bodies.rod.mass=-1",
              {"bodies.rod.mass: must be positive, got -1"});
}

TEST_F(CliErrors, ZeroMassThroughAParameterNamesTheExpression) {
  ExpectError("pend.yaml", "--set parameters.m=0",
              {"bodies.rod.mass: must be positive, got 0 (from 'm')"});
}

TEST_F(CliErrors, ZeroInertia) {
  ExpectError("pend.yaml", "--set bodies.rod.inertia=0",
              {"bodies.rod.inertia: must be positive, got 0"});
}

TEST_F(CliErrors, UnknownKeySuggestsTheNearMiss) {
  WriteVariant("mass: m,", "mas: m,");
  ExpectError("bad.yaml", "", {"bodies.rod.mas: unknown key (did you mean 'mass'?)"});
}

TEST_F(CliErrors, UnknownTopLevelKey) {
  WriteVariant("horizon:", "horizn:");
  ExpectError("bad.yaml", "", {"horizn: unknown key (did you mean 'horizon'?)"});
}

TEST_F(CliErrors, MissingField) {
  WriteVariant("mass: m, ", "");
  ExpectError("bad.yaml", "", {"bodies.rod: missing field 'mass'"});
}

TEST_F(CliErrors, MissingHorizon) {
  WriteVariant("horizon: {t0: 0, tf: 0.5}\n", "");
  ExpectError("bad.yaml", "", {"missing field 'horizon'"});
}

TEST_F(CliErrors, WrongTypeListForANumber) {
  ExpectError("pend.yaml", "--set bodies.rod.mass=[1,2]",
              {"bodies.rod.mass: expected a number, got a list"});
}

TEST_F(CliErrors, WrongTypeNumberForAPoint) {
  ExpectError("pend.yaml", "--set joints.pin.point=3",
              {"joints.pin.point: expected a list of two numbers [x, y]"});
}

TEST_F(CliErrors, WrongTypeTextForAnInteger) {
  ExpectError("pend.yaml", "--set control.intervals=2.5",
              {"control.intervals: must be an integer, got 2.5"});
}

TEST_F(CliErrors, UnknownBodyInAJoint) {
  ExpectError("pend.yaml", "--set joints.pin.body=rdo",
              {"joints.pin.body: unknown body 'rdo' (did you mean 'rod'?)"});
}

TEST_F(CliErrors, UnknownJointInACostTerm) {
  WriteVariant("- {type: control, inputs: [u], weight: 1}",
               "- {type: control, inputs: [u], weight: 1}\n    - {type: reaction, joints: [pni]}");
  ExpectError("bad.yaml", "", {"cost.running.1.joints.0: unknown joint 'pni' (did you mean 'pin'?)"});
}

TEST_F(CliErrors, UnknownCoordinate) {
  ExpectError("pend.yaml", "--set initial_state.hold=[rod.tehta]",
              {"initial_state.hold.0: unknown coordinate or velocity 'rod.tehta' "
               "(did you mean 'rod.theta'?)"});
}

TEST_F(CliErrors, UnknownCoordinateAsATargetKey) {
  WriteVariant("{type: position, coordinates: [rod.theta], target: -1.5, weight: 10}",
               "{type: position, target: {rod.thta: -1.5}, weight: 10}");
  ExpectError("bad.yaml", "", {"cost.terminal.0.target.rod.thta: unknown coordinate 'rod.thta' "
                               "(did you mean 'rod.theta'?)"});
}

TEST_F(CliErrors, ReactionComponentTheJointLacks) {
  WriteVariant("- {type: control, inputs: [u], weight: 1}",
               "- {type: control, inputs: [u], weight: 1}\n"
               "    - {type: reaction, joints: [pin], components: [fz]}");
  ExpectError("bad.yaml", "", {"cost.running.1.components: joint 'pin' has no multiplier 'fz'"});
}

TEST_F(CliErrors, FinalTimeNotAfterStart) {
  ExpectError("pend.yaml", "--set horizon.tf=0", {"horizon.tf: must be greater than t0 = 0, got 0"});
  ExpectError("pend.yaml", "--set horizon.t0=1", {"horizon.tf: must be greater than t0 = 1"});
}

TEST_F(CliErrors, NaNAndInf) {
  ExpectError("pend.yaml", "--set bodies.rod.angle=.nan", {"bodies.rod.angle: must be finite, got nan"});
  ExpectError("pend.yaml", "--set 'parameters.l=1/0'", {"parameters.l: must be finite, got inf"});
  ExpectError("pend.yaml", "--set gravity=[0,.inf]", {"gravity.1: must be finite, got inf"});
  ExpectError("pend.yaml", "--set 'bodies.rod.inertia=log(-1)'",
              {"bodies.rod.inertia: must be finite, got nan (from 'log(-1)')"});
}

TEST_F(CliErrors, ExpressionErrorsNameThePosition) {
  ExpectError("pend.yaml", "--set bodies.rod.inertia=M*l^2",
              {"bodies.rod.inertia: in 'M*l^2' at position 1: unknown name 'M' (did you mean 'm'?)"});
  ExpectError("pend.yaml", "'--set' 'bodies.rod.inertia=m*(l+1'",
              {"in 'm*(l+1' at position 7: expected ')' at the end"});
  ExpectError("pend.yaml", "--set 'parameters.m=sqrt(1,2)'",
              {"function 'sqrt' takes 1 argument, got 2"});
}

TEST_F(CliErrors, CircularParameters) {
  ExpectError("pend.yaml", "--set parameters.m=2*l --set parameters.l=m",
              {"circular definition"});
}

TEST_F(CliErrors, RedundantConstraints) {
  WriteVariant("joints:\n", "joints:\n  pin0: {type: revolute, body: rod, point: [-l, 0], other: ground}\n");
  ExpectError("bad.yaml", "", {"joint 'pin'"});
}

TEST_F(CliErrors, InitialStateThatCannotBeMadeConsistent) {
  // Every coordinate held, but the rod's centre is not where the pin puts it.
  ExpectError("pend.yaml", "--set initial_state.hold=[rod.x,rod.y,rod.theta] --set bodies.rod.position=[1,1]",
              {"initial state"});
}

TEST_F(CliErrors, InitialStateTooFarFromTheConstraints) {
  ExpectError("pend.yaml", "--set bodies.rod.position=[0.5,0.5]", {"initial state"});
}

TEST_F(CliErrors, SolveHonoursTheInitialStateMaxCorrection) {
  // The rod's centre 0.05 off the pin circle: beyond the default max_correction (0.01) solve
  // refuses the state like simulate does; with max_correction 0.1 it moves it and solves.
  const std::string off = "--set 'bodies.rod.position=[0.5*cos(-1)+0.05,0.5*sin(-1)]'";
  const RunResult refused = RunDmoc("solve pend.yaml --out out " + off, dir_);
  EXPECT_EQ(refused.exit_code, 2) << refused.err;
  EXPECT_NE(refused.err.find("initial state"), std::string::npos) << refused.err;
  EXPECT_NE(refused.err.find("more than 0.01"), std::string::npos) << refused.err;
  EXPECT_TRUE(DirectoryEmptyOrMissing(dir_ + "/out")) << "outputs left behind";
  const RunResult allowed =
      RunDmoc("solve pend.yaml --out out2 " + off + " --set initial_state.max_correction=0.1", dir_);
  EXPECT_EQ(allowed.exit_code, 0) << allowed.err;
  EXPECT_FALSE(ReadFile(dir_ + "/out2/summary.json").empty());
}

TEST_F(CliErrors, IntegratorFailureIsANumericalError) {
  ExpectError("pend.yaml", "--set solver.integrator.max_steps=2",
              {"integration failed"}, 1);
}

TEST_F(CliErrors, UnknownOverridePath) {
  ExpectError("pend.yaml", "--set bodies.rood.mass=1",
              {"--set bodies.rood.mass=1: no 'rood' in 'bodies' (did you mean 'rod'?)"});
  ExpectError("pend.yaml", "--set bodies.rod.mass",
              {"--set bodies.rod.mass: expected PATH=VALUE"});
  ExpectError("pend.yaml", "--set joints.pin.point.2=1",
              {"'joints.pin.point' is a list of 2 items: expected an index 0..1, got '2'"});
}

TEST_F(CliErrors, OverrideOfAnUnknownLeafIsRejectedByTheParser) {
  ExpectError("pend.yaml", "--set solver.max_iteratons=3",
              {"solver.max_iteratons: unknown key (did you mean 'max_iterations'?)"});
}

TEST_F(CliErrors, YamlSyntaxErrorGivesTheLine) {
  WriteVariant("joints:\n", "joints: [\n");
  ExpectError("bad.yaml", "", {"bad.yaml: line 7, column 1: YAML syntax error"});
}

TEST_F(CliErrors, MissingFile) {
  ExpectError("nothere.yaml", "", {"cannot open the file"});
}

TEST_F(CliErrors, UnknownJointType) {
  ExpectError("pend.yaml", "--set joints.pin.type=revolut",
              {"joints.pin.type: unknown joint type 'revolut' (did you mean 'revolute'?)"});
}

TEST_F(CliErrors, GuessOutsideTheBounds) {
  ExpectError("pend.yaml", "--set control.initial_guess.u=5 --set 'control.bounds={u: [-1, 1]}'",
              {"control.initial_guess.u: 5 at t = 0 is outside the bounds [-1, 1]"});
}

TEST_F(CliErrors, DuplicateKey) {
  WriteVariant("mass: m,", "mass: m, mass: 3,");
  ExpectError("bad.yaml", "", {"bodies.rod.mass: duplicate key"});
}

TEST_F(CliErrors, ReferenceContinuationMustIncrease) {
  WriteVariant("solver: {integrator:",
               "reference: {model: pendulum, continuation: [0.5, 0.2, 1]}\nsolver: {integrator:");
  ExpectError("bad.yaml", "", {"reference.continuation.1: the scales must increase, got 0.2 after 0.5"});
}

TEST_F(CliErrors, ReferenceContinuationMustEndAtTheProblem) {
  WriteVariant("solver: {integrator:",
               "reference: {model: pendulum, continuation: [0.5, 0.7]}\nsolver: {integrator:");
  ExpectError("bad.yaml", "", {"reference.continuation: the last continuation scale must be 1"});
}

TEST_F(CliErrors, ReferenceShootingIntervals) {
  WriteVariant("solver: {integrator:",
               "reference: {model: pendulum, shooting_intervals: 1}\nsolver: {integrator:");
  ExpectError("bad.yaml", "", {"reference.shooting_intervals: must be at least 2, got 1"});
}

// A misspelt parameter on the command line would otherwise be added as a new parameter that
// nothing uses: the run went ahead with m unchanged and exit 0.
TEST_F(CliErrors, SetOfAParameterTheFileLacksSuggestsTheNearMiss) {
  ExpectError("pend.yaml", "--set parameters.mm=5",
              {"--set parameters.mm=5: no parameter 'mm' in the file (did you mean 'm'?)"});
}

TEST_F(CliErrors, ParameterNothingUsesIsAWarning) {
  WriteVariant("th: -1}", "th: -1, spare: 3, also: spare}");
  const RunResult r = RunDmoc("simulate bad.yaml --out out", dir_);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("warning: bad.yaml: parameters.spare: not used by any expression"),
            std::string::npos) << r.err;
  EXPECT_NE(r.err.find("warning: bad.yaml: parameters.also: not used by any expression"),
            std::string::npos) << r.err;
  EXPECT_EQ(CountLines(r.err), 2) << r.err;
  const RunResult clean = RunDmoc("simulate pend.yaml --out out2", dir_);
  EXPECT_EQ(clean.exit_code, 0) << clean.err;
  EXPECT_EQ(clean.err, "");
}

// std::stoul threw out_of_range ("error: stoul", exit 1) for an index beyond unsigned long.
TEST_F(CliErrors, HugeListIndexNamesThePath) {
  ExpectError("pend.yaml", "--set cost.running.99999999999999999999999.weight=1",
              {"'cost.running' is a list of 1 items: expected an index 0..0, got "
               "'99999999999999999999999'"});
}

// The name names the output directory: "../x" wrote out/../x, outside out/.
TEST_F(CliErrors, ProblemNameMustBeOnePathComponent) {
  WriteVariant("name: pend", "name: ../escaped");
  const RunResult r = RunDmoc("simulate bad.yaml", dir_);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(CountLines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("error: bad.yaml: name: '../escaped' is not a valid problem name"),
            std::string::npos) << r.err;
  EXPECT_TRUE(DirectoryEmptyOrMissing(dir_ + "/out"));
  // Nothing beside the two files either (out/../escaped... would be here).
  DIR* d = ::opendir(dir_.c_str());
  ASSERT_NE(d, nullptr);
  std::vector<std::string> entries;
  while (dirent* e = ::readdir(d)) {
    const std::string n = e->d_name;
    if (n != "." && n != ".." && n != "out") entries.push_back(n);
  }
  ::closedir(d);
  EXPECT_EQ(entries.size(), 2u) << "written outside out/";
  ExpectError("pend.yaml", "--set name=a/b", {"name: 'a/b' is not a valid problem name"});
}

}  // namespace
}  // namespace apps_test
