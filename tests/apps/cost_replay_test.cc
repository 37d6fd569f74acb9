// One cost evaluator (ocp/objective/cost_evaluation.h): `dmoc simulate --controls
// DIR/summary.json` replays a solve's control and reports the J the solve reported, on the
// catalogue files with lambda-dependent running costs (PD-2b, MP-3b) and a chain (CH-4). The
// solves are cut short (a few iterations): what is compared is J of the same control, not an
// optimum.
#include <cmath>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/apps/run_dmoc.h"

namespace apps_test {
namespace {

nlohmann::json Summary(const std::string& dir) {
  return nlohmann::json::parse(ReadFile(dir + "/summary.json"));
}

struct ReplayCase {
  const char* file;
  const char* sets;  // to keep the solve short
};

class CostReplay : public ::testing::TestWithParam<ReplayCase> {};

TEST_P(CostReplay, SimulateReproducesTheSolvesCost) {
  const ReplayCase c = GetParam();
  const std::string dir = MakeTempDir();
  const std::string file = std::string("problems/") + c.file;
  const RunResult solve =
      RunDmoc("solve " + file + " --quiet " + c.sets + " --out '" + dir + "/solve'");
  // Cut short, the solve stops without converging (exit 1) but writes its outputs.
  ASSERT_TRUE(solve.exit_code == 0 || solve.exit_code == 1) << solve.out << solve.err;
  const RunResult simulate = RunDmoc("simulate " + file + " " + c.sets + " --controls '" + dir +
                                     "/solve/summary.json' --out '" + dir + "/simulate'");
  ASSERT_EQ(simulate.exit_code, 0) << simulate.out << simulate.err;
  const nlohmann::json solved = Summary(dir + "/solve"), simulated = Summary(dir + "/simulate");
  const double j_solve = solved["J"].get<double>(), j_simulate = simulated["J"].get<double>();
  // The solve moved away from the initial guess: the replayed control is the solve's own.
  ASSERT_GT(solved["iterations"].get<int>(), 0);
  EXPECT_NEAR(j_simulate, j_solve, 1e-9 * std::abs(j_solve)) << c.file;
  EXPECT_NEAR(simulated["J_running"].get<double>(), solved["J_running"].get<double>(),
              1e-9 * std::abs(j_solve))
      << c.file;
  EXPECT_NEAR(simulated["J_terminal"].get<double>(), solved["J_terminal"].get<double>(),
              1e-9 * std::abs(j_solve))
      << c.file;
}

INSTANTIATE_TEST_SUITE_P(
    Catalogue, CostReplay,
    ::testing::Values(
        ReplayCase{"pd-2b.yaml", "--set control.intervals=20 --set solver.max_iterations=3"},
        ReplayCase{"mp-3b.yaml", "--set control.intervals=20 --set solver.max_iterations=3"},
        ReplayCase{"ch-4.yaml", "--set control.intervals=10 --set solver.max_iterations=3"}),
    [](const ::testing::TestParamInfo<ReplayCase>& info) {
      std::string name = info.param.file;
      name = name.substr(0, name.find('.'));
      for (char& ch : name) ch = ch == '-' ? '_' : ch;
      return name;
    });

}  // namespace
}  // namespace apps_test
