// MinimizerOptions::cancel: a stop request (the Python module's Ctrl-C) read before every
// evaluation and every iteration. Set from the iteration callback, it ends every method right
// after that iteration, with no further evaluation, as kInterrupted at the last accepted point;
// set before the start, nothing is evaluated; ocp::Solve stops its stages and skips the final
// solve. No clock is involved: the request is made at a fixed iteration.
#include <atomic>

#include <gtest/gtest.h>

#include "ocp/minimizers/minimize.h"
#include "ocp/objective/ocp_objective.h"
#include "ocp/solve.h"
#include "testing/catalogue_problems.h"

namespace ocp {
namespace {

constexpr int kStopAt = 3;

dae::IntegratorOptions Tolerances() {
  dae::IntegratorOptions o;
  o.rtol = 1e-8;
  o.atol = 1e-10;
  return o;
}

// Evaluations the records account for: every evaluation up to the last record.
long RecordedEvaluations(const SolverSummary& s) {
  long n = 0;
  for (const IterationRecord& r : s.iterations) n += r.evaluations;
  return n;
}

class CancelEveryMethod : public ::testing::TestWithParam<Method> {};

TEST_P(CancelEveryMethod, StopsRightAfterTheIterationThatAskedForIt) {
  const Problem problem = MakeCatalogueProblem("PD-2b", ControlKind::kPiecewiseLinear, 20);
  OcpObjective objective(problem, Tolerances());
  std::atomic<bool> cancel{false};
  MinimizerOptions options;
  options.method = GetParam();
  options.gradient_tolerance = 1e-12;
  options.cancel = &cancel;
  options.iteration_callback = [&](const IterationRecord& r) {
    if (r.iteration == kStopAt) cancel = true;
  };
  Eigen::VectorXd c = problem.InitialCoefficients();
  SolverSummary summary;
  Minimize(options, &objective, &c, &summary);
  EXPECT_EQ(summary.termination_type, TerminationType::kInterrupted) << summary.message;
  EXPECT_STREQ(TerminationTypeName(summary.termination_type), "INTERRUPTED");
  EXPECT_EQ(summary.num_iterations, kStopAt);
  EXPECT_TRUE(summary.IsSolutionUsable());
  EXPECT_EQ(summary.num_evaluations, RecordedEvaluations(summary)) << "evaluated after the request";
  // The point returned is the last accepted one: its J is the last record's.
  double cost = 0.0;
  std::string error;
  ASSERT_TRUE(objective.Evaluate(c, &cost, nullptr, &error)) << error;
  EXPECT_EQ(cost, summary.final_cost);
}

INSTANTIATE_TEST_SUITE_P(Methods, CancelEveryMethod,
                         ::testing::Values(Method::kLbfgs, Method::kSweep, Method::kNewtonCg));

TEST(Cancel, ARequestBeforeTheStartEvaluatesNothing) {
  const Problem problem = MakeCatalogueProblem("PD-2b", ControlKind::kPiecewiseLinear, 20);
  OcpObjective objective(problem, Tolerances());
  std::atomic<bool> cancel{true};
  MinimizerOptions options;
  options.cancel = &cancel;
  Eigen::VectorXd c = problem.InitialCoefficients();
  SolverSummary summary;
  Minimize(options, &objective, &c, &summary);
  EXPECT_EQ(summary.termination_type, TerminationType::kInterrupted) << summary.message;
  EXPECT_EQ(summary.num_evaluations, 0);
  EXPECT_FALSE(summary.IsSolutionUsable());
  EXPECT_EQ(objective.counters().forward_solves, 0);
}

// ocp::Solve in stages (coarse grid, loose, requested): the request in the first stage ends the
// whole solve, and the final solve is skipped.
TEST(Cancel, SolveStopsItsStagesAndSkipsTheFinalSolve) {
  const Problem problem = MakeCatalogueProblem("PD-2b", ControlKind::kPiecewiseLinear, 40);
  std::atomic<bool> cancel{false};
  SolverOptions options;
  options.integrator = Tolerances();
  options.gradient_tolerance = 1e-10;
  options.cancel = &cancel;
  ASSERT_TRUE(UsesMeshContinuation(options, problem, false));
  ASSERT_TRUE(UsesAccuracyContinuation(options));
  options.iteration_callback = [&](const IterationRecord& r) {
    if (r.iteration == kStopAt) cancel = true;
  };
  SolverSummary summary;
  Solution solution;
  Solve(options, problem, &summary, &solution);
  EXPECT_EQ(summary.termination_type, TerminationType::kInterrupted) << summary.message;
  EXPECT_EQ(summary.num_iterations, kStopAt);
  EXPECT_FALSE(solution.ok);
  EXPECT_EQ(solution.message, "interrupted");
  EXPECT_EQ(solution.coefficients.size(), problem.InitialCoefficients().size());
}

}  // namespace
}  // namespace ocp
