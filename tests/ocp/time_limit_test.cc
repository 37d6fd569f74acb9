// SolverOptions::time_limit_seconds inside an evaluation: MinimizerMonitor hands the deadline to
// the objective (Objective::SetDeadline), whose forward integrator and adjoint solver check it
// in their residual callbacks, so that one long evaluation cannot overrun the limit; the solve
// ends with kTimeLimit at the last accepted point, or, when the limit expires inside the first
// evaluation, says that no point was evaluated and reports no cost.
//
// Time here is a WorkClock (common::ScopedClock): it advances by a fixed tick per reading, and
// the readings are the deadline checks of every residual and the monitor's own, so a limit is
// reached after a fixed amount of work on any machine under any load. Each test calibrates the
// tick so that one evaluation at its starting point takes a round number of clock seconds.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include "common/deadline.h"
#include "testing/catalogue_problems.h"
#include "ocp/minimizers/minimize.h"
#include "ocp/objective/ocp_objective.h"
#include "ocp/solve.h"

namespace ocp {
namespace {

using Clock = std::chrono::steady_clock;

// The work clock: time = readings * tick.
std::atomic<long> g_readings{0};
std::atomic<double> g_tick_seconds{1e-6};
common::TimePoint WorkNow() {
  const double t = static_cast<double>(++g_readings) * g_tick_seconds.load();
  return common::TimePoint(std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double>(t)));
}

class WorkClock {
 public:
  WorkClock() : installed_(&WorkNow) { g_readings = 0; }
  // Sets the tick so that evaluating `objective` at c takes `seconds` of this clock (with a
  // deadline far away, so that every residual reads the clock as it does under a limit).
  void Calibrate(Objective* objective, const Eigen::VectorXd& c, double seconds) {
    objective->SetDeadline(Now() + std::chrono::hours(1000000));
    const long before = g_readings;
    double cost = 0;
    Eigen::VectorXd g;
    std::string error;
    EXPECT_TRUE(objective->Evaluate(c, &cost, &g, &error)) << error;
    const long readings = g_readings - before;
    objective->SetDeadline(common::TimePoint::max());
    ASSERT_GT(readings, 100) << "too few clock readings per evaluation for a fine clock";
    g_tick_seconds = seconds / static_cast<double>(readings);
  }
  static common::TimePoint Now() { return common::Now(); }
  static long readings() { return g_readings; }
  static double SecondsSince(common::TimePoint t) {
    return std::chrono::duration<double>(common::Now() - t).count();
  }

 private:
  common::ScopedClock installed_;
};

dae::IntegratorOptions FileTolerances() {
  dae::IntegratorOptions o;
  o.rtol = 1e-9;
  o.atol = 1e-11;
  return o;
}

// A deadline already past: the forward solve stops at its first residual, with the message.
TEST(TimeLimit, ForwardSolveStopsAtThePassedDeadline) {
  const Problem problem = MakeCatalogueProblem("MP-3b", ControlKind::kPiecewiseLinear, 100);
  OcpObjective obj(problem, FileTolerances());
  const Eigen::VectorXd c = Eigen::VectorXd::Constant(obj.num_parameters(), 1.0);
  WorkClock clock;
  clock.Calibrate(&obj, c, 1.0);
  obj.SetDeadline(WorkClock::Now());
  double cost = 0;
  Eigen::VectorXd g;
  std::string error;
  const auto start = WorkClock::Now();
  EXPECT_FALSE(obj.Evaluate(c, &cost, &g, &error));
  EXPECT_LT(WorkClock::SecondsSince(start), 0.01);
  // At IDAS's first residual, just after t0.
  EXPECT_NE(error.find("time limit reached during the forward solve at t = "), std::string::npos)
      << error;
  EXPECT_NE(error.find("(segment 1 of 100)"), std::string::npos) << error;
  // Cleared, the same evaluation succeeds.
  obj.SetDeadline(common::TimePoint::max());
  EXPECT_TRUE(obj.Evaluate(c, &cost, &g, &error)) << error;
}

// The deadline passes between the forward and the backward solve: the adjoint stops.
TEST(TimeLimit, BackwardSolveStopsAtThePassedDeadline) {
  const Problem problem = MakeCatalogueProblem("PD-2b", ControlKind::kPiecewiseLinear, 100);
  OcpObjective obj(problem, FileTolerances());
  const Eigen::VectorXd c = Eigen::VectorXd::Constant(obj.num_parameters(), 3.0);
  WorkClock clock;
  clock.Calibrate(&obj, c, 1.0);
  double cost = 0;
  std::string error;
  Eigen::VectorXd g;
  ASSERT_TRUE(obj.Evaluate(c, &cost, &g, &error)) << error;  // recorded for the adjoint
  const ParameterizedControl u(obj.parameterization(), c);
  obj.SetDeadline(WorkClock::Now());
  const auto start = WorkClock::Now();
  const AdjointResult r = obj.adjoint_solver().Solve(u, &g);
  EXPECT_LT(WorkClock::SecondsSince(start), 0.01);
  EXPECT_FALSE(r.ok);
  EXPECT_TRUE(r.time_limit);
  EXPECT_NE(r.message.find("time limit reached during the backward solve at t = "),
            std::string::npos)
      << r.message;
  EXPECT_EQ(r.attempts, 1);  // no retries with other first steps after the deadline
}

// MP-3b from the file's initial guess (an evaluation 0.1 s of the work clock) with a limit a few
// evaluations long: L-BFGS (ocp::Minimize on N = 100; ocp::Solve might first run a coarse
// stage) ends with kTimeLimit within the limit plus one iteration, and the returned point is
// the last accepted one (J there is the last record's).
TEST(TimeLimit, MinimizeEndsWithTimeLimitAtTheLastAcceptedPoint) {
  const Problem problem = MakeCatalogueProblem("MP-3b", ControlKind::kPiecewiseLinear, 100);
  SolverOptions options;
  options.method = Method::kLbfgs;
  options.integrator = FileTolerances();
  options.gradient_tolerance = 1e-12;  // not reachable in the time
  options.time_limit_seconds = 0.4;
  OcpObjective obj(problem, options.integrator);
  Eigen::VectorXd c = Eigen::VectorXd::Zero(obj.num_parameters());
  WorkClock clock;
  clock.Calibrate(&obj, c, 0.1);
  SolverSummary summary;
  Minimize(options, &obj, &c, &summary);
  EXPECT_EQ(summary.termination_type, TerminationType::kTimeLimit) << summary.message;
  double longest_iteration = 0.0;
  for (const IterationRecord& r : summary.iterations)
    longest_iteration = std::max(longest_iteration, r.iteration_time_seconds);
  std::printf("time limit %.2f s: optimiser %.3f s (longest iteration %.3f s), %d iterations; "
              "%s\n",
              options.time_limit_seconds, summary.total_time_seconds, longest_iteration,
              summary.num_iterations, summary.message.c_str());
  EXPECT_GE(summary.total_time_seconds, options.time_limit_seconds);
  EXPECT_LT(summary.total_time_seconds, 2.0 * options.time_limit_seconds + longest_iteration);
  double cost = 0;
  Eigen::VectorXd g;
  std::string error;
  ASSERT_TRUE(obj.Evaluate(c, &cost, &g, &error)) << error;  // the deadline is cleared
  EXPECT_NEAR(cost, summary.final_cost, 1e-12 * std::abs(summary.final_cost));
}

// ocp::Solve with the same limit: kTimeLimit, and the limit holds for the optimisation.
TEST(TimeLimit, SolveEndsWithTimeLimit) {
  const Problem problem = MakeCatalogueProblem("MP-3b", ControlKind::kPiecewiseLinear, 100);
  SolverOptions options;
  options.method = Method::kLbfgs;
  options.integrator = FileTolerances();
  options.gradient_tolerance = 1e-12;
  options.time_limit_seconds = 0.3;
  WorkClock clock;
  {
    OcpObjective obj(problem, options.integrator);
    clock.Calibrate(&obj, problem.InitialCoefficients(), 0.1);
  }
  SolverSummary summary;
  Solution solution;
  Solve(options, problem, &summary, &solution);
  ASSERT_TRUE(solution.ok) << solution.message;
  EXPECT_EQ(summary.termination_type, TerminationType::kTimeLimit) << summary.message;
  EXPECT_LT(summary.total_time_seconds, 2.0 * options.time_limit_seconds + 0.2);
  // The message quotes the solve's limit, not what was left of it for the last stage.
  EXPECT_NE(summary.message.find("time limit 3.000e-01 s"), std::string::npos) << summary.message;
}

// The deadline stops an evaluation in progress: a limit far below one evaluation's time ends
// the solve right after the limit, not after the evaluation (the initial point's here).
TEST(TimeLimit, AnEvaluationInProgressStopsAtTheLimit) {
  const Problem problem = MakeCatalogueProblem("MP-3b", ControlKind::kPiecewiseLinear, 100);
  SolverOptions options;
  options.method = Method::kLbfgs;
  options.integrator = FileTolerances();
  options.integrator.rtol = 1e-11;  // an evaluation of 0.2 s of the work clock
  options.integrator.atol = 1e-13;
  options.time_limit_seconds = 0.01;
  OcpObjective obj(problem, options.integrator);
  Eigen::VectorXd c = Eigen::VectorXd::Zero(obj.num_parameters());
  WorkClock clock;
  clock.Calibrate(&obj, c, 0.2);
  SolverSummary summary;
  const auto start = WorkClock::Now();
  Minimize(options, &obj, &c, &summary);
  const double wall = WorkClock::SecondsSince(start);
  std::printf("time limit %.3f s: ended after %.3f s: %s\n", options.time_limit_seconds, wall,
              summary.message.c_str());
  EXPECT_EQ(summary.termination_type, TerminationType::kTimeLimit) << summary.message;
  EXPECT_NE(summary.message.find("time limit reached during the forward solve at t = "),
            std::string::npos)
      << summary.message;
  EXPECT_LT(wall, 0.08);
  // The objective's deadline is cleared when the solve ends.
  double cost = 0;
  Eigen::VectorXd g;
  std::string error;
  EXPECT_TRUE(obj.Evaluate(c, &cost, &g, &error)) << error;
}

// A limit that expires inside the first evaluation: no point was evaluated, and the summary
// says so instead of "the last accepted point is returned", with NaN costs instead of a 0 that
// was never computed. ocp::Solve's final solve still simulates the initial guess (after the
// limit is lifted): that is the cost the outputs report.
TEST(TimeLimit, ALimitInsideTheFirstEvaluationReportsNoPointAndNoCost) {
  const Problem problem = MakeCatalogueProblem("MP-3b", ControlKind::kPiecewiseLinear, 100);
  SolverOptions options;
  options.method = Method::kLbfgs;
  options.integrator = FileTolerances();
  options.time_limit_seconds = 0.05;  // half an evaluation
  options.accuracy_continuation = false;  // one stage: Solve's first evaluation is this one
  options.mesh_continuation_intervals = 0;
  OcpObjective obj(problem, options.integrator);
  Eigen::VectorXd c = problem.InitialCoefficients();
  WorkClock clock;
  clock.Calibrate(&obj, c, 0.1);
  SolverSummary summary;
  Minimize(options, &obj, &c, &summary);
  EXPECT_EQ(summary.termination_type, TerminationType::kTimeLimit) << summary.message;
  EXPECT_FALSE(summary.IsSolutionUsable());
  EXPECT_NE(summary.message.find("no point was evaluated"), std::string::npos) << summary.message;
  EXPECT_EQ(summary.message.find("last accepted point"), std::string::npos) << summary.message;
  EXPECT_TRUE(std::isnan(summary.final_cost)) << summary.final_cost;
  EXPECT_TRUE(std::isnan(summary.initial_cost)) << summary.initial_cost;

  Solution solution;
  SolverSummary solve_summary;
  Solve(options, problem, &solve_summary, &solution);
  EXPECT_EQ(solve_summary.termination_type, TerminationType::kTimeLimit) << solve_summary.message;
  EXPECT_TRUE(std::isnan(solve_summary.final_cost)) << solve_summary.final_cost;
  ASSERT_TRUE(solution.ok) << solution.message;
  double cost = 0;
  Eigen::VectorXd g;
  std::string error;
  ASSERT_TRUE(obj.Evaluate(problem.InitialCoefficients(), &cost, &g, &error)) << error;
  EXPECT_NEAR(solution.cost, cost, 1e-9 * std::abs(cost));
}

// A limit used up before the first stage of a continuation started is still a time limit,
// not an invalid (non-positive) limit for that stage.
TEST(TimeLimit, ALimitUsedUpBeforeTheFirstStageIsATimeLimit) {
  const Problem problem = MakeCatalogueProblem("MP-3b", ControlKind::kPiecewiseLinear, 100);
  SolverOptions options;
  options.method = Method::kLbfgs;
  options.integrator = FileTolerances();
  options.mesh_continuation_intervals = 10;
  options.time_limit_seconds = 1e-300;
  ASSERT_TRUE(UsesMeshContinuation(options, problem, false));
  SolverSummary summary;
  Solution solution;
  Solve(options, problem, &summary, &solution);
  EXPECT_EQ(summary.termination_type, TerminationType::kTimeLimit) << summary.message;
  EXPECT_TRUE(solution.ok) << solution.message;
}

}  // namespace
}  // namespace ocp
