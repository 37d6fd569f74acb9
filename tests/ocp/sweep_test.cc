// Suh's forward-backward sweep (ocp/sweep_solver.h) on the analytic objectives.
#include "ocp/sweep_solver.h"

#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "analytic_objectives.h"
#include "ocp/minimize.h"

namespace ocp_test {
namespace {

using ocp::Method;
using ocp::SolverOptions;
using ocp::SolverSummary;
using ocp::TerminationType;

constexpr double kOptimumTolerance = 1e-6;

// G^-1 H = I + K, K of rank 2 with eigenvalues up to ~ 1.3 weight: the sweep with omega = 1
// contracts for weight < ~1.5 (|1 - (1 + k)| < 1); a larger weight needs a smaller omega.
LqObjective MakeLq(ControlBasis::Kind kind, int intervals, double weight, double grading = 1.0) {
  return LqObjective(ControlBasis(kind, intervals, 1.0, grading), weight, Eigen::Vector2d(0, 0),
                     Eigen::Vector2d(1.0, 0.0));
}

SolverOptions SweepOptions(double gradient_tolerance) {
  SolverOptions options;
  options.method = Method::kSweep;
  options.gradient_tolerance = gradient_tolerance;
  options.cost_tolerance = 0.0;
  options.max_iterations = 2000;
  options.max_evaluations = 5000;
  return options;
}

void Report(const char* what, const SolverSummary& s) {
  std::printf("[counts] %-44s %-10s iterations %4d evaluations %4ld\n", what,
              ocp::MethodName(s.method), s.num_iterations, s.num_evaluations);
}

TEST(Sweep, ReachesTheLqOptimum) {
  LqObjective lq = MakeLq(ControlBasis::kPiecewiseLinear, 50, 0.5, 5.0);
  const Eigen::VectorXd star = lq.UnconstrainedSolution();
  Eigen::VectorXd c = Eigen::VectorXd::Zero(lq.num_parameters());
  SolverSummary summary;
  ocp::Minimize(SweepOptions(1e-10), &lq, &c, &summary);
  Report("LQ graded PL N=50, weight 0.5", summary);
  EXPECT_EQ(summary.termination_type, TerminationType::kConverged) << summary.message;
  EXPECT_LT((c - star).lpNorm<Eigen::Infinity>(), kOptimumTolerance * star.lpNorm<Eigen::Infinity>());
  // One forward and one backward solve per trial.
  EXPECT_EQ(summary.forward_solves, summary.num_evaluations);
  EXPECT_EQ(summary.backward_solves, summary.num_evaluations);
}

TEST(Sweep, FirstSweepWithOmegaOneIsTheStationarityUpdate) {
  // From c = 0 the update c <- c - G^-1 dJ/dc with omega = 1 gives c_1 = -G^-1 g(0) exactly.
  LqObjective lq = MakeLq(ControlBasis::kPiecewiseConstant, 20, 0.5);
  Eigen::VectorXd c0 = Eigen::VectorXd::Zero(lq.num_parameters()), g0;
  double J0;
  std::string error;
  ASSERT_TRUE(lq.Evaluate(c0, &J0, &g0, &error));
  const Eigen::VectorXd expected = -lq.ApplyInverseGram(g0);
  SolverOptions options = SweepOptions(1e-12);
  options.max_iterations = 1;
  Eigen::VectorXd c = c0;
  SolverSummary summary;
  ocp::Minimize(options, &lq, &c, &summary);
  ASSERT_EQ(summary.num_iterations, 1);
  EXPECT_LT((c - expected).lpNorm<Eigen::Infinity>(), 1e-12 * expected.lpNorm<Eigen::Infinity>());
  EXPECT_EQ(summary.iterations[1].step_size, 1.0);
}

TEST(Sweep, HalvesOmegaWhenTheCostIncreases) {
  // Terminal weight 10: omega = 1 overshoots the stiff terminal modes and J grows; the
  // safeguard halves omega until the sweep contracts, and it still converges.
  LqObjective lq = MakeLq(ControlBasis::kPiecewiseConstant, 40, 10.0);
  const Eigen::VectorXd star = lq.UnconstrainedSolution();
  Eigen::VectorXd c = Eigen::VectorXd::Zero(lq.num_parameters());
  SolverSummary summary;
  ocp::Minimize(SweepOptions(1e-8), &lq, &c, &summary);
  Report("LQ PC N=40, weight 10", summary);
  EXPECT_EQ(summary.termination_type, TerminationType::kConverged) << summary.message;
  EXPECT_LT((c - star).lpNorm<Eigen::Infinity>(), 1e-6 * star.lpNorm<Eigen::Infinity>());
  EXPECT_LT(summary.iterations.back().step_size, 1.0);
  EXPECT_GT(summary.num_evaluations, summary.num_iterations);  // rejected trials
  for (size_t i = 1; i < summary.iterations.size(); ++i)
    EXPECT_LE(summary.iterations[i].cost, summary.iterations[i - 1].cost);
}

TEST(Sweep, NeedsMoreSolvesThanLbfgs) {
  // DESIGN.md 2.4 expects the gradient methods to need far fewer state/adjoint solves.
  long evaluations[2];
  for (int i = 0; i < 2; ++i) {
    LqObjective lq = MakeLq(ControlBasis::kPiecewiseConstant, 40, 10.0);
    Eigen::VectorXd c = Eigen::VectorXd::Zero(lq.num_parameters());
    SolverOptions options = SweepOptions(1e-8);
    options.method = i == 0 ? Method::kSweep : Method::kLbfgs;
    SolverSummary summary;
    ocp::Minimize(options, &lq, &c, &summary);
    Report("LQ PC N=40, weight 10", summary);
    ASSERT_EQ(summary.termination_type, TerminationType::kConverged) << summary.message;
    evaluations[i] = summary.num_evaluations;
  }
  EXPECT_GT(evaluations[0], 3 * evaluations[1]);
}

TEST(Sweep, ProjectsOntoTheBounds) {
  for (auto kind : {ControlBasis::kPiecewiseConstant, ControlBasis::kPiecewiseLinear}) {
    LqObjective lq = MakeLq(kind, 60, 0.5, 3.0);
    const Eigen::VectorXd star = lq.PlaceBoundedSolution(1.5, -1.0, 1.0);
    Eigen::VectorXd c = Eigen::VectorXd::Zero(lq.num_parameters());
    SolverSummary summary;
    ocp::Minimize(SweepOptions(1e-10), &lq, &c, &summary);
    Report(kind == ControlBasis::kPiecewiseConstant
               ? "LQ with active bounds, graded PC N=60, weight 0.5"
               : "LQ with active bounds, graded PL N=60, weight 0.5",
           summary);
    EXPECT_EQ(summary.termination_type, TerminationType::kConverged) << summary.message;
    EXPECT_LT((c - star).lpNorm<Eigen::Infinity>(), kOptimumTolerance);
    EXPECT_LE(c.maxCoeff(), 1.0);
    EXPECT_GE(c.minCoeff(), -1.0);
  }
}

TEST(Sweep, GivesUpAfterTheAllowedHalvings) {
  // Evaluation fails everywhere except at the start: every trial is rejected.
  LqObjective lq = MakeLq(ControlBasis::kPiecewiseConstant, 10, 0.5);
  FailingObjective failing(&lq, 0.0);
  Eigen::VectorXd c = Eigen::VectorXd::Zero(lq.num_parameters());
  SolverOptions options = SweepOptions(1e-10);
  options.sweep_max_halvings = 4;
  SolverSummary summary;
  ocp::Minimize(options, &failing, &c, &summary);
  EXPECT_EQ(summary.termination_type, TerminationType::kEvaluationFailure) << summary.message;
  EXPECT_EQ(summary.num_evaluations, 1 + 5);
  EXPECT_NE(summary.message.find("integration failed"), std::string::npos) << summary.message;
  EXPECT_TRUE(summary.IsSolutionUsable());
  EXPECT_EQ(c, Eigen::VectorXd::Zero(lq.num_parameters()));
}

TEST(Sweep, FailureAtTheInitialPointIsReported) {
  LqObjective lq = MakeLq(ControlBasis::kPiecewiseConstant, 10, 0.5);
  FailingObjective failing(&lq, 1.0);
  Eigen::VectorXd c = Eigen::VectorXd::Constant(lq.num_parameters(), 2.0);
  SolverSummary summary;
  ocp::Minimize(SweepOptions(1e-8), &failing, &c, &summary);
  EXPECT_EQ(summary.termination_type, TerminationType::kEvaluationFailure);
  EXPECT_FALSE(summary.IsSolutionUsable());
}

}  // namespace
}  // namespace ocp_test
