// solve, simulate, reference, compare and check through the binary: the outputs' format, the
// optimum against the minimal-coordinate reference, and the optimiser's failures.
#include <cmath>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/apps/run_dmoc.h"

namespace apps_test {
namespace {

nlohmann::json Summary(const std::string& dir) {
  return nlohmann::json::parse(ReadFile(dir + "/summary.json"));
}

std::string FirstLine(const std::string& text) { return text.substr(0, text.find('\n')); }

int CountRows(const std::string& csv) { return CountLines(csv) - 1; }

// SM-1c is linear-quadratic: the descriptor optimum on 20 cubic-spline intervals (the file's
// control) and the reference (continuous control) agree to the integration error, and J of the
// reference is the catalogue's J* = 4.1308424976.
TEST(Commands, SolveAndReferenceAgreeOnTheSlidingMasses) {
  const std::string dir = MakeTempDir();
  const RunResult solve = RunDmoc("solve problems/sm-1c.yaml --set control.intervals=20 --out '" +
                                  dir + "/solve' --plot");
  ASSERT_EQ(solve.exit_code, 0) << solve.out << solve.err;
  // The iteration log: a header and a line per iteration (0 .. iterations).
  EXPECT_NE(solve.out.find("iter"), std::string::npos);
  const nlohmann::json s = Summary(dir + "/solve");
  for (const char* key : {"problem", "J", "converged", "stop_reason", "iterations",
                          "forward_solves", "backward_solves", "gradient_norm", "wall_seconds",
                          "max_constraint_violation", "multiplier_convention"}) {
    EXPECT_TRUE(s.contains(key)) << key;
  }
  EXPECT_EQ(s["problem"], "sm-1c");
  EXPECT_TRUE(s["converged"].get<bool>());
  // The optimiser's settings as the file gives them, and the norm its test compared.
  EXPECT_EQ(s["solver"]["method"], "lbfgs");
  EXPECT_EQ(s["solver"]["max_iterations"].get<int>(), 200);
  EXPECT_EQ(s["solver"]["gradient_tolerance"].get<double>(), 1e-6);
  EXPECT_TRUE(s["solver"]["time_limit"].is_null());
  EXPECT_LE(s["relative_gradient_norm"].get<double>(), 1e-6);
  EXPECT_GT(s["relative_gradient_norm"].get<double>(), 0.0);
  EXPECT_GE(s["forward_solves"].get<int>(), s["backward_solves"].get<int>());
  EXPECT_LT(s["max_constraint_violation"].get<double>(), 1e-8);
  const std::string csv = ReadFile(dir + "/solve/trajectory.csv");
  EXPECT_EQ(FirstLine(csv),
            "t,u,mass1.x,mass1.y,mass1.theta,mass2.x,mass2.y,mass2.theta,mass1.vx,mass1.vy,"
            "mass1.omega,mass2.vx,mass2.vy,mass2.omega,guide1.fn,guide1.m,guide2.fn,guide2.m,"
            "tie.f");
  EXPECT_EQ(CountRows(csv), 81);  // the 21 control nodes and 3 samples inside each interval
  for (const char* png : {"controls.png", "coordinates.png", "velocities.png", "reactions.png"}) {
    EXPECT_EQ(ReadFile(dir + "/solve/" + png).substr(1, 3), "PNG") << png;
  }

  const RunResult ref = RunDmoc("reference problems/sm-1c.yaml --set control.intervals=20 --quiet "
                                "--out '" + dir + "/ref'");
  ASSERT_EQ(ref.exit_code, 0) << ref.out << ref.err;
  const double j_ref = Summary(dir + "/ref")["J"].get<double>();
  EXPECT_NEAR(j_ref, 4.1308424976, 1e-9);
  // The spline's discretisation error in J is far below the integration error at rtol 1e-9
  // (measured J - J* = -1.5e-8 = -3.6e-9 J*).
  const double j = s["J"].get<double>();
  EXPECT_NEAR(j, j_ref, 1e-7 * j_ref);
  // Every kind writes its coefficients: for the spline N + 3 of them.
  ASSERT_TRUE(s["control"].contains("coefficients")) << s.dump();
  EXPECT_EQ(s["control"]["coefficients"].size(), 23u);

  const RunResult cmp = RunDmoc("compare '" + dir + "/solve' '" + dir + "/ref'");
  ASSERT_EQ(cmp.exit_code, 0) << cmp.err;
  EXPECT_NE(cmp.out.find("time grid: the same"), std::string::npos) << cmp.out;
  // Every column is listed with its largest difference; the trajectories are close.
  std::istringstream lines(cmp.out);
  std::string line;
  int columns = 0;
  while (std::getline(lines, line)) {
    std::istringstream cells(line);
    std::string name;
    double diff = 0.0;
    if (cells >> name >> diff && name.find('.') != std::string::npos) {
      ++columns;
      EXPECT_LT(diff, 0.05) << line;
    }
  }
  EXPECT_EQ(columns, 17) << cmp.out;  // 12 coordinates/velocities and 5 multipliers (u has no dot)

  // --columns picks the overlays; an unknown column is an input error naming it.
  const RunResult plot = RunDmoc("compare '" + dir + "/solve' '" + dir +
                                 "/ref' --plot --columns u,tie.f");
  ASSERT_EQ(plot.exit_code, 0) << plot.err;
  EXPECT_EQ(ReadFile(dir + "/solve/compare_tie.f.png").substr(1, 3), "PNG");
  EXPECT_EQ(ReadFile(dir + "/solve/compare_u.png").substr(1, 3), "PNG");
  EXPECT_EQ(ReadFile(dir + "/solve/compare_mass1.x.png"), "");
  const RunResult bad = RunDmoc("compare '" + dir + "/solve' '" + dir +
                                "/ref' --plot --columns u,nope");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("'nope'"), std::string::npos) << bad.err;
}

TEST(Commands, SimulateWritesTheSameOutputsAndReadsAControlCsv) {
  const std::string dir = MakeTempDir();
  WriteFile(dir + "/u.csv", "t,u\n0,0\n1,5\n");
  const RunResult r = RunDmoc("simulate problems/pd-2a.yaml --set control.intervals=10 --controls '" +
                              dir + "/u.csv' --out '" + dir + "/sim'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json s = Summary(dir + "/sim");
  EXPECT_EQ(s["command"], "simulate");
  EXPECT_EQ(FirstLine(ReadFile(dir + "/sim/trajectory.csv")),
            "t,u,rod.x,rod.y,rod.theta,rod.vx,rod.vy,rod.omega,pin.fx,pin.fy");
  // PD-2a's J = 1/2 int u^2 dt with u = 5 t: 25/6.
  EXPECT_NEAR(s["J"].get<double>(), 25.0 / 6.0, 1e-6);
}

// A solve's summary.json as --controls replays its control exactly (the cubic spline's node
// samples in trajectory.csv do not determine it: interpolated linearly they moved CH-4's J by
// 2.7e-6); a summary of another grid is an input error naming both.
TEST(Commands, SimulateReplaysASolveFromItsSummary) {
  const std::string dir = MakeTempDir();
  const RunResult solve = RunDmoc("solve problems/sm-1c.yaml --quiet --set control.intervals=10 "
                                  "--out '" + dir + "/solve'");
  ASSERT_EQ(solve.exit_code, 0) << solve.err;
  const RunResult sim = RunDmoc("simulate problems/sm-1c.yaml --set control.intervals=10 "
                                "--controls '" + dir + "/solve/summary.json' --out '" + dir +
                                "/sim'");
  ASSERT_EQ(sim.exit_code, 0) << sim.err;
  // The solve's J comes from the objective's quadrature, simulate's from its own: they agree to
  // the integration error (measured 3.9e-9); the trajectory.csv's samples, interpolated
  // linearly, miss the spline by more (7.1e-8).
  const double j_solve = Summary(dir + "/solve")["J"].get<double>();
  const double j_sim = Summary(dir + "/sim")["J"].get<double>();
  EXPECT_NEAR(j_sim, j_solve, 2e-8 * j_solve);
  const RunResult csv = RunDmoc("simulate problems/sm-1c.yaml --set control.intervals=10 "
                                "--controls '" + dir + "/solve/trajectory.csv' --out '" + dir +
                                "/csv'");
  ASSERT_EQ(csv.exit_code, 0) << csv.err;
  const double j_csv = Summary(dir + "/csv")["J"].get<double>();
  EXPECT_GT(std::abs(j_csv - j_solve), 3.0 * std::abs(j_sim - j_solve));
  const RunResult other = RunDmoc("simulate problems/sm-1c.yaml --set control.intervals=5 "
                                  "--controls '" + dir + "/solve/summary.json' --out '" + dir +
                                  "/other'");
  EXPECT_EQ(other.exit_code, 2);
  EXPECT_NE(other.err.find("control: cubic_spline on 10 intervals, the problem has cubic_spline "
                           "on 5"), std::string::npos) << other.err;
  EXPECT_FALSE(std::ifstream(dir + "/other/summary.json").good());
  // A simulation's summary has no coefficients to replay.
  const RunResult again = RunDmoc("simulate problems/sm-1c.yaml --set control.intervals=10 "
                                  "--controls '" + dir + "/sim/summary.json' --out '" + dir +
                                  "/again'");
  EXPECT_EQ(again.exit_code, 2);
  EXPECT_NE(again.err.find("control.coefficients: missing (not the summary.json of a solve)"),
            std::string::npos) << again.err;
}

// --init resumes a solve from the control a summary.json holds: a solve stopped after one
// iteration finishes from there at the J of an uninterrupted solve, a converged one starts
// converged (no iteration), and a summary of another control grid is refused before anything
// runs.
TEST(Commands, SolveResumesFromASummary) {
  const std::string dir = MakeTempDir();
  const std::string args = "solve problems/sm-1c.yaml --quiet --set control.intervals=10 ";
  const RunResult full = RunDmoc(args + "--out '" + dir + "/full'");
  ASSERT_EQ(full.exit_code, 0) << full.err;
  const RunResult cut = RunDmoc(args + "--set solver.max_iterations=1 --out '" + dir + "/cut'");
  ASSERT_EQ(cut.exit_code, 1) << cut.err;
  const RunResult resumed =
      RunDmoc(args + "--init '" + dir + "/cut/summary.json' --out '" + dir + "/resumed'");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  const nlohmann::json f = Summary(dir + "/full"), c = Summary(dir + "/cut"),
                       r = Summary(dir + "/resumed");
  EXPECT_FALSE(c["converged"].get<bool>());
  EXPECT_TRUE(r["converged"].get<bool>());
  const double j = f["J"].get<double>();
  EXPECT_LT(r["J"].get<double>(), c["J"].get<double>());
  EXPECT_NEAR(r["J"].get<double>(), j, 1e-8 * j);
  const RunResult again =
      RunDmoc(args + "--init '" + dir + "/full/summary.json' --out '" + dir + "/again'");
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(Summary(dir + "/again")["iterations"], 0);
  EXPECT_NEAR(Summary(dir + "/again")["J"].get<double>(), j, 1e-10 * j);
  const RunResult other = RunDmoc("solve problems/sm-1c.yaml --quiet --set control.intervals=5 "
                                  "--init '" + dir + "/full/summary.json' --out '" + dir +
                                  "/other'");
  EXPECT_EQ(other.exit_code, 2);
  EXPECT_NE(other.err.find("control: cubic_spline on 10 intervals, the problem has cubic_spline "
                           "on 5"), std::string::npos) << other.err;
  EXPECT_FALSE(std::ifstream(dir + "/other/summary.json").good());
}

// --threads only moves the wall time: CH-2's Gauss-Newton rows on one thread or split across
// two give the same solve, digit for digit; --threads 0 is refused.
TEST(Commands, SolveThreadsDoNotChangeTheResult) {
  const std::string dir = MakeTempDir();
  const std::string args = "solve problems/ch-2.yaml --quiet --set control.intervals=10 "
                           "--set solver.gradient_tolerance=1e-5 ";
  const RunResult one = RunDmoc(args + "--threads 1 --out '" + dir + "/one'");
  ASSERT_EQ(one.exit_code, 0) << one.err;
  const RunResult two = RunDmoc(args + "--threads 2 --out '" + dir + "/two'");
  ASSERT_EQ(two.exit_code, 0) << two.err;
  const nlohmann::json a = Summary(dir + "/one"), b = Summary(dir + "/two");
  EXPECT_EQ(a["J"], b["J"]);
  EXPECT_EQ(a["iterations"], b["iterations"]);
  EXPECT_EQ(a["control"]["coefficients"], b["control"]["coefficients"]);
  EXPECT_EQ(a["backward_solves"], b["backward_solves"]);
  EXPECT_EQ(a["solver"]["threads"], 1);
  EXPECT_EQ(b["solver"]["threads"], 2);
  const RunResult zero = RunDmoc(args + "--threads 0 --out '" + dir + "/zero'");
  EXPECT_NE(zero.exit_code, 0);
  EXPECT_NE(zero.err.find("--threads"), std::string::npos) << zero.err;
  EXPECT_FALSE(std::ifstream(dir + "/zero/summary.json").good());
}

TEST(Commands, SetReachesTheReference) {
  const std::string dir = MakeTempDir();
  const RunResult r = RunDmoc("reference problems/pd-2b.yaml --quiet --set bodies.rod.inertia=1 "
                              "--out '" + dir + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("bodies.rod.inertia: must be that of a uniform rod"), std::string::npos)
      << r.err;
}

// reference.shooting_intervals and reference.continuation reach the reference solver (CH-8
// needs them: 20 intervals and a fine ladder); on CH-2 they change the path, not the extremal.
TEST(Commands, ReferenceTakesItsShootingOptionsFromTheFile) {
  const std::string dir = MakeTempDir();
  const RunResult base = RunDmoc("reference problems/ch-2.yaml --quiet --out '" + dir + "/base'");
  ASSERT_EQ(base.exit_code, 0) << base.err;
  const RunResult set = RunDmoc("reference problems/ch-2.yaml --quiet "
                                "--set reference.shooting_intervals=20 "
                                "--set 'reference.continuation=[0.2, 0.5, 1]' --out '" + dir +
                                "/set'");
  ASSERT_EQ(set.exit_code, 0) << set.err;
  const nlohmann::json a = Summary(dir + "/base"), b = Summary(dir + "/set");
  EXPECT_NE(b["message"].get<std::string>().find("3 continuation steps"), std::string::npos)
      << b["message"];
  EXPECT_EQ(a["message"].get<std::string>().find("3 continuation steps"), std::string::npos)
      << a["message"];
  EXPECT_NEAR(b["J"].get<double>(), a["J"].get<double>(), 1e-10 * a["J"].get<double>());
}

TEST(Commands, CheckReportsTheModel) {
  const RunResult r = RunDmoc("check problems/mp-3b.yaml");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* fragment : {"bodies (2)", "degrees of freedom: 6 coordinates - 4 independent "
                               "constraints = 2", "rank 4 of 4 (full row rank)",
                               "derivative check at t0", "(ok)", "check: ok"}) {
    EXPECT_NE(r.out.find(fragment), std::string::npos) << fragment << "\n" << r.out;
  }
}

// check --gradient: the adjoint gradient of the file's problem against central differences and
// the Taylor test, from the command line; a wrong gradient would exit 1.
TEST(Commands, CheckGradientAgreesWithFiniteDifferences) {
  const RunResult r = RunDmoc("check problems/pd-2b.yaml --gradient --set control.intervals=10");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const size_t at = r.out.find("gradient check at the initial guess: max relative error ");
  ASSERT_NE(at, std::string::npos) << r.out;
  std::istringstream rest(r.out.substr(at + 56));
  double error = 1.0;
  rest >> error;
  EXPECT_LT(error, 1e-5) << r.out;
  std::string word;
  double slope = 0.0;
  rest >> word >> word >> word >> slope;  // ", Taylor slope 2.xxx"
  EXPECT_NEAR(slope, 2.0, 0.3) << r.out;
  // The differences run at rtol 1e-11 with restarts; the file's own integration (across the
  // spline's nodes at rtol 1e-9) is compared with the checked gradient.
  EXPECT_NE(r.out.find("the file's integration (rtol 1e-09, across continuous nodes) gives it "
                       "within "), std::string::npos) << r.out;
}

// At u* = 0 given as the guess the gradient vanishes: nothing to divide by (a relative check
// would report "max relative error 1 ... FAILED" on SM-1a, PD-2a and MP-3a).
TEST(Commands, CheckGradientAtAStationaryGuess) {
  const RunResult r = RunDmoc("check problems/pd-2a.yaml --gradient --set control.intervals=10");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("the gradient vanishes"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("check: ok"), std::string::npos) << r.out;
}

TEST(Commands, OptimiserThatDoesNotConvergeSaysSoAndExitsNonZero) {
  const std::string dir = MakeTempDir();
  const RunResult r = RunDmoc("solve problems/sm-1c.yaml --set control.intervals=10 "
                              "--set solver.max_iterations=1 --quiet --out '" + dir + "'");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(CountLines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("problems/sm-1c.yaml: the optimiser did not converge (NO_CONVERGENCE)"),
            std::string::npos) << r.err;
  // The outputs of the last iterate are complete, and say it did not converge.
  EXPECT_FALSE(Summary(dir)["converged"].get<bool>());
}

TEST(Commands, OptimiserWhoseEvaluationsFailLeavesNoOutputs) {
  const std::string dir = MakeTempDir();
  const RunResult r = RunDmoc("solve problems/sm-1c.yaml --set solver.integrator.max_steps=3 "
                              "--quiet --out '" + dir + "/out'");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(CountLines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("problems/sm-1c.yaml: the optimiser failed"), std::string::npos) << r.err;
  EXPECT_TRUE(ReadFile(dir + "/out/summary.json").empty());
}

// A time limit that expires inside the first evaluation (1 ns: before the first residual) used
// to write nothing while the message said the last accepted point was returned. The outputs are
// now the initial guess's, simulated, marked not converged with stop_reason TIME_LIMIT, and J
// is the simulated one (the same as `simulate` gives).
TEST(Commands, ATimeLimitInsideTheFirstEvaluationWritesTheInitialGuess) {
  const std::string dir = MakeTempDir();
  std::string text = ReadFile(std::string(DMOC_SOURCE_DIR) + "/problems/pd-2b.yaml");
  const size_t at = text.find("  method: lbfgs\n");
  ASSERT_NE(at, std::string::npos);
  text.insert(at, "  time_limit: 1e-9\n");
  WriteFile(dir + "/pd-2b.yaml", text);
  const RunResult solve = RunDmoc("solve '" + dir + "/pd-2b.yaml' --quiet --set "
                                  "control.intervals=10 --out '" + dir + "/solve'");
  EXPECT_EQ(solve.exit_code, 1) << solve.out << solve.err;
  EXPECT_EQ(CountLines(solve.err), 1) << solve.err;
  EXPECT_NE(solve.err.find("did not converge (TIME_LIMIT)"), std::string::npos) << solve.err;
  const nlohmann::json s = Summary(dir + "/solve");
  EXPECT_FALSE(s["converged"].get<bool>());
  EXPECT_EQ(s["stop_reason"], "TIME_LIMIT");
  EXPECT_NE(s["message"].get<std::string>().find("no point was evaluated"), std::string::npos)
      << s["message"];
  EXPECT_EQ(s["iterations"].get<int>(), 0);
  const RunResult sim = RunDmoc("simulate '" + dir + "/pd-2b.yaml' --set control.intervals=10 "
                                "--out '" + dir + "/sim'");
  ASSERT_EQ(sim.exit_code, 0) << sim.err;
  const double j = Summary(dir + "/sim")["J"].get<double>();
  ASSERT_TRUE(s["J"].is_number()) << s["J"];
  EXPECT_GT(j, 0.0);
  // The same control integrated by two paths (the solve's objective, simulate's control
  // function) at the file's rtol 1e-9: equal to the integration error (2.5e-9 relative here).
  EXPECT_NEAR(s["J"].get<double>(), j, 1e-7 * j);
  EXPECT_EQ(CountRows(ReadFile(dir + "/solve/trajectory.csv")),
            CountRows(ReadFile(dir + "/sim/trajectory.csv")));
}

// An --out that cannot be written is exit 2 naming it before any work (it used to be found
// after the solve, minutes lost on the chains): nothing of the solve is printed.
TEST(Commands, AnUnwritableOutIsRefusedBeforeTheSolve) {
  const std::string dir = MakeTempDir();
  WriteFile(dir + "/file", "not a directory\n");
  const std::string out = dir + "/file/sub";
  for (const char* command : {"solve", "reference", "simulate"}) {
    const RunResult r = RunDmoc(std::string(command) + " problems/pd-2b.yaml --set "
                                "control.intervals=10 --out '" + out + "'");
    EXPECT_EQ(r.exit_code, 2) << command << "\n" << r.out << r.err;
    EXPECT_EQ(CountLines(r.err), 1) << command << "\n" << r.err;
    EXPECT_NE(r.err.find(out + ": cannot create the directory"), std::string::npos)
        << command << "\n" << r.err;
    EXPECT_EQ(r.out, "") << command;
  }
}

// solve and simulate have their own default directories (out/<name> and out/<name>-simulate;
// reference out/<name>-reference): a simulation no longer overwrites the solve's outputs.
TEST(Commands, SolveAndSimulateDoNotShareTheDefaultDirectory) {
  const std::string dir = MakeTempDir();
  const std::string file = std::string(DMOC_SOURCE_DIR) + "/problems/sm-1c.yaml";
  const RunResult solve = RunDmoc("solve '" + file + "' --quiet --set control.intervals=10", dir);
  ASSERT_EQ(solve.exit_code, 0) << solve.err;
  const RunResult sim = RunDmoc("simulate '" + file + "' --set control.intervals=10", dir);
  ASSERT_EQ(sim.exit_code, 0) << sim.err;
  EXPECT_EQ(Summary(dir + "/out/sm-1c")["command"], "solve");
  EXPECT_EQ(Summary(dir + "/out/sm-1c-simulate")["command"], "simulate");
}

}  // namespace
}  // namespace apps_test
