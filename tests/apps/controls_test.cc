// The control signals the apps hand to the integrator (apps/loaded_problem.h): the file's
// initial guess and a control read from CSV. Both say where u itself is continuous
// (dae::ControlFunction::IsContinuousAt), which lets the forward integrator cross those
// breakpoints without a restart (IntegratorOptions::restart_at_continuous_breakpoints = false).
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "apps/loaded_problem.h"
#include "tests/apps/run_dmoc.h"

namespace apps {
namespace {

const std::string kPd2b = std::string(DMOC_SOURCE_DIR) + "/problems/pd-2b.yaml";

// Largest |u(b-) - u(b+)| over the breakpoints: the value on the piece ending at b against the
// value on the piece starting there.
double LargestJump(const dae::ControlFunction& u) {
  const std::vector<double> b = u.Breakpoints();
  double jump = 0.0;
  for (size_t i = 0; i < b.size(); ++i) {
    Eigen::VectorXd left, right;
    u.Eval(b[i], static_cast<int>(i), &left, nullptr);
    u.Eval(b[i], static_cast<int>(i) + 1, &right, nullptr);
    jump = std::max(jump, (left - right).cwiseAbs().maxCoeff());
  }
  return jump;
}

// The control of a CSV: 21 samples of a kinked signal on [0, 1] (a table starting after t0 too,
// so that the constant continuation before the first row meets the table).
std::string WriteControlCsv(const std::string& dir, double first_t) {
  std::string csv = "t,u\n";
  const int n = 20;
  for (int k = 0; k <= n; ++k) {
    const double t = first_t + (1.0 - first_t) * k / n;
    csv += std::to_string(t) + "," + std::to_string(30.0 * std::sin(3.0 * t) + (k % 2) * 5.0) + "\n";
  }
  const std::string path = dir + "/u.csv";
  apps_test::WriteFile(path, csv);
  return path;
}

TEST(TabulatedControl, ContinuousAtEveryInteriorSample) {
  const LoadedProblem p = LoadProblem(kPd2b, {});
  const std::string dir = apps_test::MakeTempDir();
  for (double first_t : {0.0, 0.2}) {
    const auto u = TabulatedControlFromCsv(p, WriteControlCsv(dir, first_t));
    const std::vector<double> b = u->Breakpoints();
    ASSERT_EQ(b.size(), first_t == 0.0 ? 19u : 20u) << first_t;
    for (size_t i = 0; i < b.size(); ++i) EXPECT_TRUE(u->IsContinuousAt(static_cast<int>(i)));
    // What IsContinuousAt promises: the one-sided values agree (linear interpolation, the
    // decimal CSV values reproduce exactly).
    EXPECT_LT(LargestJump(*u), 1e-12) << first_t;
    EXPECT_FALSE(u->IsContinuousAt(-1));
    EXPECT_FALSE(u->IsContinuousAt(static_cast<int>(b.size())));
  }
}

TEST(InitialGuessControl, ForwardsContinuityOfTheParameterization) {
  // Piecewise linear: continuous at every node.
  const LoadedProblem linear =
      LoadProblem(kPd2b, {"control.initial_guess={u: 10*sin(pi*t)}", "control.intervals=10"});
  const auto ul = InitialGuessControl(linear);
  ASSERT_EQ(ul->Breakpoints().size(), 9u);
  for (int i = 0; i < 9; ++i) EXPECT_TRUE(ul->IsContinuousAt(i)) << i;
  EXPECT_LT(LargestJump(*ul), 1e-12);
  // Piecewise constant: a jump at every node, so every breakpoint restarts.
  const LoadedProblem constant =
      LoadProblem(kPd2b, {"control.initial_guess={u: 10*sin(pi*t)}", "control.intervals=10",
                          "control.parameterization=piecewise_constant"});
  const auto uc = InitialGuessControl(constant);
  ASSERT_EQ(uc->Breakpoints().size(), 9u);
  for (int i = 0; i < 9; ++i) EXPECT_FALSE(uc->IsContinuousAt(i)) << i;
  EXPECT_GT(LargestJump(*uc), 0.5);  // 10 (sin(pi 0.15) - sin(pi 0.05)) = 2.97 at the first node
}

// The use of IsContinuousAt: a CSV control integrated across its samples without restarts gives
// the J of the restarted integration (both at the file's rtol 1e-9) in fewer steps.
TEST(TabulatedControl, SimulatesAcrossItsSamplesWithoutRestarts) {
  LoadedProblem p = LoadProblem(kPd2b, {});
  const std::string dir = apps_test::MakeTempDir();
  const auto u = TabulatedControlFromCsv(p, WriteControlCsv(dir, 0.0));
  p.spec.solver.options.integrator.restart_at_continuous_breakpoints = true;  // the file: false
  const SimulationResult restarted = Simulate(p, *u);
  p.spec.solver.options.integrator.restart_at_continuous_breakpoints = false;
  const SimulationResult merged = Simulate(p, *u);
  ASSERT_TRUE(restarted.ok) << restarted.message;
  ASSERT_TRUE(merged.ok) << merged.message;
  EXPECT_NEAR(merged.cost, restarted.cost, 1e-6 * restarted.cost);
  EXPECT_LT(merged.max_constraint_violation, 1e-8);
  EXPECT_LT(merged.trajectory.stats.steps, restarted.trajectory.stats.steps);
}

}  // namespace
}  // namespace apps
