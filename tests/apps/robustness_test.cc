// Inputs that used to crash dmoc or end in a raw exception text, through the real binary: each
// now gives one line naming the culprit and exit code 2 (issue 18, "No crash, right exit
// code"), and nothing is written. Also the command line's own errors, --version and an unknown
// command.
#include <dirent.h>

#include <cstdlib>
#include <string>

#include <gtest/gtest.h>

#include "apps/expression.h"
#include "apps/memory_estimate.h"
#include "common/input_error.h"
#include "ocp/problem/control_parameterization.h"
#include "tests/apps/run_dmoc.h"

namespace apps_test {
namespace {

const std::string kPd2b = std::string(DMOC_SOURCE_DIR) + "/problems/pd-2b.yaml";

bool EmptyOrMissing(const std::string& path) {
  DIR* d = ::opendir(path.c_str());
  if (!d) return true;
  int entries = 0;
  while (dirent* e = ::readdir(d)) {
    const std::string name = e->d_name;
    entries += name != "." && name != "..";
  }
  ::closedir(d);
  return entries == 0;
}

class Robustness : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = MakeTempDir();
    ASSERT_FALSE(dir_.empty());
  }
  // Runs dmoc ARGS in the test directory: exit code 2, one line on stderr with every fragment,
  // no output directory.
  RunResult ExpectInputError(const std::string& args, const std::vector<std::string>& fragments) {
    const RunResult r = RunDmoc(args, dir_);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_EQ(CountLines(r.err), 1) << r.err;
    EXPECT_EQ(r.err.rfind("error: ", 0), 0u) << r.err;
    for (const std::string& f : fragments) EXPECT_NE(r.err.find(f), std::string::npos) << r.err;
    EXPECT_TRUE(EmptyOrMissing(dir_ + "/out")) << "outputs left behind";
    return r;
  }
  std::string dir_;
};

// SIGSEGV before: the nodes overflowed to inf and the spline's collocation matrix was factorised
// without a check.
TEST_F(Robustness, HorizonSoLongThatTheGridOverflows) {
  ExpectInputError("simulate '" + kPd2b + "' --out out --set horizon.tf=1e308",
                   {"pd-2b.yaml: control: 100 intervals on [0, 1e+308] give no grid of finite, "
                    "increasing times"});
}

TEST(ControlGrid, NonFiniteOrCoincidentNodesAreRefused) {
  for (ocp::ControlKind kind : {ocp::ControlKind::kPiecewiseConstant,
                                ocp::ControlKind::kPiecewiseLinear, ocp::ControlKind::kCubicSpline}) {
    EXPECT_THROW(ocp::ControlParameterization(kind, 1, 0.0, 1e308, 100), common::InputError);
    EXPECT_THROW(ocp::ControlParameterization(kind, 1, 1.0, 1.0 + 1e-15, 100), common::InputError);
    EXPECT_NO_THROW(ocp::ControlParameterization(kind, 1, 0.0, 1e300, 100));
  }
}

// Stack overflow before: one recursion per parenthesis.
TEST_F(Robustness, ExpressionNestedFiftyThousandDeep) {
  const std::string deep = "1+" + std::string(50000, '(') + "1" + std::string(50000, ')');
  std::string text = ReadFile(kPd2b);
  const std::string from = "m: 10 ";
  ASSERT_NE(text.find(from), std::string::npos);
  text.replace(text.find(from), from.size(), "m: " + deep + " ");
  WriteFile(dir_ + "/deep.yaml", text);
  const RunResult r = ExpectInputError(
      "simulate deep.yaml --out out",
      {"deep.yaml: parameters.m: in '", "(100003 characters) at position 203: nested too deeply"});
  EXPECT_LT(r.err.size(), 400u) << "the message quotes an excerpt, not the whole expression";
}

TEST(ExpressionDepth, TwoHundredLevelsParseAndMoreAreRefused) {
  const apps::ExpressionScope none;
  auto nested = [](int levels) {
    return std::string(levels - 1, '(') + "2" + std::string(levels - 1, ')');
  };
  EXPECT_EQ(apps::EvaluateExpression(nested(200), none), 2.0);
  EXPECT_THROW(apps::EvaluateExpression(nested(201), none), apps::ExpressionError);
  EXPECT_EQ(apps::EvaluateExpression(std::string(199, '-') + "2", none), -2.0);
  EXPECT_THROW(apps::EvaluateExpression(std::string(100000, '-') + "2", none),
               apps::ExpressionError);
  std::string power = "1";
  for (int i = 0; i < 100000; ++i) power += "^1";
  EXPECT_THROW(apps::EvaluateExpression(power, none), apps::ExpressionError);
}

// "basic_filebuf::underflow error reading the file: Is a directory", exit 1, before.
TEST_F(Robustness, DirectoryWhereAFileIsExpected) {
  ExpectInputError("simulate . --out out", {"error: .: is a directory, not a file"});
  ExpectInputError("simulate '" + kPd2b + "' --out out --controls .",
                   {"error: .: is a directory, not a file"});
  ExpectInputError("solve '" + kPd2b + "' --out out --init " + dir_,
                   {"is a directory, not a file"});
  ExpectInputError("batch . --out out", {"error: .: is a directory, not a file"});
}

// std::bad_alloc after 42 s and 3.5 GB before; now refused before anything is allocated.
TEST_F(Robustness, GridTooLargeForMemoryIsRefusedUpFront) {
  ExpectInputError("simulate '" + kPd2b + "' --out out --set control.intervals=10000000",
                   {"pd-2b.yaml: control.intervals: 10000000 intervals need about ",
                    " GiB for a solve", "more than the limit of 8 GiB"});
  ExpectInputError("solve '" + kPd2b + "' --out out --set control.intervals=1000000000",
                   {"control.intervals: 1000000000 intervals need about "});
}

TEST(MemoryEstimate, GrowsWithTheGridAndTheLimitFollowsTheEnvironment) {
  apps::SolveSize size;
  size.nq = 3;
  size.nlambda = 2;
  size.nu = 1;
  size.kind = ocp::ControlKind::kPiecewiseConstant;
  size.intervals = 300;
  size.options.integrator.checkpoint_steps = 1000;
  const double pc300 = apps::EstimateSolveBytes(size);
  // Measured peak resident size of this solve (PD-2b, piecewise constant, 300 intervals,
  // checkpoint_steps 1000, two iterations; docs/limits.md): 420 MB.
  EXPECT_GT(pc300, 0.5 * 420e6);
  EXPECT_LT(pc300, 2.0 * 420e6);
  size.intervals = 3000;
  EXPECT_NEAR(apps::EstimateSolveBytes(size) / pc300, 10.0, 0.1);
  EXPECT_TRUE(apps::MemoryRefusal(size).empty() == (apps::EstimateSolveBytes(size) <= 8.0 * (1 << 30)));
  ::setenv("DMOC_MEMORY_LIMIT_GB", "0.1", 1);
  EXPECT_NE(apps::MemoryRefusal(size).find("more than the limit of 102 MiB"), std::string::npos)
      << apps::MemoryRefusal(size);
  ::setenv("DMOC_MEMORY_LIMIT_GB", "nonsense", 1);
  EXPECT_EQ(apps::MemoryLimitBytes(), 8.0 * (1 << 30));
  ::unsetenv("DMOC_MEMORY_LIMIT_GB");
}

// "the model's analytic derivatives disagree with differences" (check, exit 1) and "the
// quadrature integrand is not finite" (simulate, solve, exit 1) before.
TEST_F(Robustness, ValuesThatOverflowAreNamed) {
  const std::string mass = "bodies.rod.mass: the weight, mass 1e+308 times gravity [0, -9.81], "
                           "overflows";
  ExpectInputError("check '" + kPd2b + "' --set parameters.m=1e308", {mass});
  ExpectInputError("simulate '" + kPd2b + "' --out out --set parameters.m=1e308", {mass});
  ExpectInputError("solve '" + kPd2b + "' --out out --set parameters.m=1e308", {mass});
  ExpectInputError("check '" + kPd2b + "' --set parameters.m=1e-320",
                   {"bodies.rod.mass: 1e-320 is too small: 1 / mass overflows"});
  ExpectInputError("check '" + kPd2b + "' --set parameters.omega0=1e200",
                   {"pd-2b.yaml: the kinetic energy at the initial state overflows"});
}

// Exit 1 with a numerical failure before: the NaN reached the integrator.
TEST_F(Robustness, NonFiniteValueInAControlsCsv) {
  WriteFile(dir_ + "/u.csv", "t,u\n0,1\n0.5,nan\n1,2\n");
  ExpectInputError("simulate '" + kPd2b + "' --out out --controls u.csv",
                   {"error: u.csv:3: column 'u': must be finite, got 'nan'"});
  WriteFile(dir_ + "/u.csv", "t,u\n0,1\ninf,2\n");
  ExpectInputError("simulate '" + kPd2b + "' --out out --controls u.csv",
                   {"error: u.csv:3: column 't': must be finite, got 'inf'"});
}

// Found by fuzz_controls_csv: sample times 2.5e-321 apart made the linear pieces' rate infinite
// (and a breakpoint IDAS cannot step to); so did a jump between huge values.
TEST_F(Robustness, ControlsCsvSamplesTooCloseOrARateThatOverflows) {
  WriteFile(dir_ + "/u.csv", "t,u\n0,1\n0.251e-320,-3\n1,0\n");
  ExpectInputError("simulate '" + kPd2b + "' --out out --controls u.csv",
                   {"error: u.csv: t increases by 2.51e-321 after 0, less than 1e-12: sample "
                    "times this close cannot be integrated"});
  WriteFile(dir_ + "/u.csv", "t,u\n0,1e308\n0.5,-1e308\n1,0\n");
  ExpectInputError("simulate '" + kPd2b + "' --out out --controls u.csv",
                   {"error: u.csv: input 'u' changes from 1e+308 to -1e+308 between t = 0 and "
                    "0.5: its rate overflows"});
}

// "error: stoul", exit 1, before.
TEST_F(Robustness, OverrideIndexBeyondEveryList) {
  ExpectInputError("check '" + kPd2b + "' --set joints.pin.point.99999999999999999999=1",
                   {"'joints.pin.point' is a list of 2 items: expected an index 0..1, got "
                    "'99999999999999999999'"});
}

// 10^7 jobs expanded in memory before.
TEST_F(Robustness, ManifestGridThatExpandsBeyondTheJobLimit) {
  std::string grid;
  for (int k = 0; k < 7; ++k) {
    grid += std::string(k ? ", " : "") + "p" + std::to_string(k) + ": [0,1,2,3,4,5,6,7,8,9]";
  }
  WriteFile(dir_ + "/m.yaml", "jobs:\n  - {file: pd-2b.yaml, grid: {" + grid + "}}\n");
  ExpectInputError("batch m.yaml --out out", {"m.yaml: jobs.0: the manifest expands to more than "
                                              "100000 jobs"});
}

// CLI11's own exit codes (104-114) before.
TEST_F(Robustness, CommandLineErrorsExitWithTwo) {
  ExpectInputError("", {"a command is required: 'check', 'simulate', 'solve'"});
  ExpectInputError("solve", {"FILE is required"});
  ExpectInputError("solve '" + kPd2b + "' --bogus", {"--bogus"});
  ExpectInputError("--bogus", {"unknown option '--bogus'"});
  ExpectInputError("compare onlyone", {"DIR_B is required"});
  ExpectInputError("solve '" + kPd2b + "' --threads", {"--threads"});
  ExpectInputError("batch m.txt", {"--out is required"});
}

TEST_F(Robustness, ThreadsZeroSaysAtLeastOne) {
  const RunResult r = ExpectInputError("solve '" + kPd2b + "' --out out --threads 0",
                                       {"error: --threads: must be at least 1, got 0"});
  EXPECT_LT(r.err.size(), 120u) << r.err;
  ExpectInputError("solve '" + kPd2b + "' --out out --threads two",
                   {"--threads: expected an integer, got 'two'"});
  ExpectInputError("batch m.txt --out out --jobs 0", {"--jobs: must be at least 1, got 0"});
}

TEST_F(Robustness, UnknownCommandListsTheCommands) {
  ExpectInputError("slove x.yaml", {"error: unknown command 'slove' (did you mean 'solve'?); "
                                    "commands: 'check', 'simulate', 'solve', 'reference', "
                                    "'compare', ", "'batch'"});
}

TEST_F(Robustness, VersionPrintsTheProjectVersion) {
  const RunResult r = RunDmoc("--version", dir_);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, std::string("dmoc ") + DMOC_VERSION + "\n");
}

TEST_F(Robustness, HelpStillExitsZero) {
  EXPECT_EQ(RunDmoc("--help", dir_).exit_code, 0);
  EXPECT_EQ(RunDmoc("solve --help", dir_).exit_code, 0);
}

}  // namespace
}  // namespace apps_test
