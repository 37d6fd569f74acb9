// Truncated Newton with a trust region (ocp/minimizers/newton_cg.h) on the analytic objectives, against L-BFGS on the same
// problems: the evaluation counts (each one forward + one backward solve) are the measure.
#include "ocp/minimizers/newton_cg.h"

#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "analytic_objectives.h"
#include "ocp/minimizers/minimize.h"

namespace ocp_test {
namespace {

using ocp::Method;
using ocp::SolverOptions;
using ocp::SolverSummary;
using ocp::TerminationType;

constexpr double kOptimumTolerance = 1e-6;

LqObjective MakeLq(ControlBasis::Kind kind, int intervals, double grading = 1.0) {
  return LqObjective(ControlBasis(kind, intervals, 1.0, grading), 100.0, Eigen::Vector2d(0, 0),
                     Eigen::Vector2d(1.0, 0.0));
}

PendulumObjective MakePendulum(int intervals) {
  return PendulumObjective(ControlBasis(ControlBasis::kPiecewiseConstant, intervals, 3.0), 4,
                           100.0, Eigen::Vector2d(0, 0), Eigen::Vector2d(M_PI, 0.0));
}

// The rod of PD-2 (m = 10, l = 1) in q = theta + pi/2 from theta = -0.5236, theta' = 1 to
// theta = -1.57 at rest in 1 s, terminal weight 100, cost 1/2 integral u^2.
PendulumObjective MakePdLikeRod(int intervals) {
  return PendulumObjective(ControlBasis(ControlBasis::kPiecewiseConstant, intervals, 1.0), 4,
                           100.0, Eigen::Vector2d(M_PI / 2 - 0.5236, 1.0),
                           Eigen::Vector2d(M_PI / 2 - 1.57, 0.0), 3.0 * 9.81 / 4.0, 3.0 / 40.0);
}

SolverOptions Options(Method method, double gradient_tolerance) {
  SolverOptions options;
  options.method = method;
  options.gradient_tolerance = gradient_tolerance;
  options.cost_tolerance = 0.0;
  return options;
}

void Report(const char* what, const SolverSummary& s) {
  std::printf("[counts] %-40s %-10s iterations %3d evaluations %4ld (gradients %4ld, Hv %3ld)\n",
              what, ocp::MethodName(s.method), s.num_iterations, s.num_evaluations,
              s.num_gradient_evaluations, s.num_hessian_vector_products);
}

TEST(NewtonCg, ReachesTheLqOptimumInOneNewtonStep) {
  // G^-1 H = I + rank 2: preconditioned CG is exact after 3 products, and the unit step lands
  // on the minimiser of the quadratic.
  LqObjective lq = MakeLq(ControlBasis::kPiecewiseConstant, 50);
  const Eigen::VectorXd star = lq.UnconstrainedSolution();
  Eigen::VectorXd c = Eigen::VectorXd::Zero(lq.num_parameters());
  SolverSummary summary;
  ocp::Minimize(Options(Method::kNewtonCg, 1e-8), &lq, &c, &summary);
  Report("LQ PC N=50", summary);
  EXPECT_EQ(summary.termination_type, TerminationType::kConverged) << summary.message;
  EXPECT_LT((c - star).lpNorm<Eigen::Infinity>(), kOptimumTolerance * star.lpNorm<Eigen::Infinity>());
  EXPECT_LE(summary.num_evaluations, 8);
  EXPECT_EQ(summary.forward_solves, summary.num_evaluations);
}

TEST(NewtonCg, EvaluationCountDoesNotGrowWithTheNumberOfIntervals) {
  long evaluations[2];
  const int sizes[2] = {50, 400};
  for (int i = 0; i < 2; ++i) {
    LqObjective lq = MakeLq(ControlBasis::kPiecewiseLinear, sizes[i], 20.0);
    const Eigen::VectorXd star = lq.UnconstrainedSolution();
    Eigen::VectorXd c = Eigen::VectorXd::Zero(lq.num_parameters());
    SolverSummary summary;
    ocp::Minimize(Options(Method::kNewtonCg, 1e-8), &lq, &c, &summary);
    Report(i == 0 ? "LQ graded PL N=50" : "LQ graded PL N=400", summary);
    ASSERT_EQ(summary.termination_type, TerminationType::kConverged) << summary.message;
    EXPECT_LT((c - star).lpNorm<Eigen::Infinity>(),
              kOptimumTolerance * star.lpNorm<Eigen::Infinity>());
    evaluations[i] = summary.num_evaluations;
  }
  EXPECT_LE(std::abs(evaluations[1] - evaluations[0]), 2);
}

TEST(NewtonCg, UsesTheObjectivesHessianVectorProduct) {
  LqObjective lq = MakeLq(ControlBasis::kPiecewiseConstant, 50);
  lq.OfferHessian(true);
  const Eigen::VectorXd star = lq.UnconstrainedSolution();
  Eigen::VectorXd c = Eigen::VectorXd::Zero(lq.num_parameters());
  SolverSummary summary;
  ocp::Minimize(Options(Method::kNewtonCg, 1e-8), &lq, &c, &summary);
  Report("LQ PC N=50, exact Hv from the objective", summary);
  EXPECT_EQ(summary.termination_type, TerminationType::kConverged) << summary.message;
  EXPECT_LT((c - star).lpNorm<Eigen::Infinity>(), 1e-9 * star.lpNorm<Eigen::Infinity>());
  EXPECT_GE(summary.num_hessian_vector_products, 2);
  // Only the initial point and the accepted step are evaluated.
  EXPECT_EQ(summary.num_evaluations, 2);
}

TEST(NewtonCg, ForwardAndCentralDifferencesBothConverge) {
  for (bool central : {false, true}) {
    PendulumObjective pendulum = MakePendulum(50);
    Eigen::VectorXd c = Eigen::VectorXd::Zero(pendulum.num_parameters());
    SolverOptions options = Options(Method::kNewtonCg, 1e-9);
    options.newton_cg_central_differences = central;
    SolverSummary summary;
    ocp::Minimize(options, &pendulum, &c, &summary);
    Report(central ? "pendulum, central differences" : "pendulum, forward differences", summary);
    EXPECT_EQ(summary.termination_type, TerminationType::kConverged) << summary.message;
    EXPECT_LE(summary.final_relative_gradient_norm, 1e-9);
  }
}

TEST(NewtonCg, ReachesTheRosenbrockMinimum) {
  // Non-convex: CG meets negative curvature on the way from (-1.2, 1).
  RosenbrockObjective rosenbrock(2);
  Eigen::VectorXd c(2);
  c << -1.2, 1.0;
  SolverSummary summary;
  ocp::Minimize(Options(Method::kNewtonCg, 1e-10), &rosenbrock, &c, &summary);
  Report("Rosenbrock 2-d from (-1.2, 1)", summary);
  EXPECT_EQ(summary.termination_type, TerminationType::kConverged) << summary.message;
  EXPECT_LT((c - Eigen::Vector2d(1, 1)).norm(), kOptimumTolerance);
  // The trust region follows negative curvature to its boundary (a line search along the
  // truncated CG step needed 195 evaluations here).
  EXPECT_LE(summary.num_evaluations, 120);
}

TEST(NewtonCg, FindsAnOptimumWithActiveBounds) {
  for (auto kind : {ControlBasis::kPiecewiseConstant, ControlBasis::kPiecewiseLinear}) {
    LqObjective lq = MakeLq(kind, 60, 5.0);
    const Eigen::VectorXd star = lq.PlaceBoundedSolution(1.5, -1.0, 1.0);
    Eigen::VectorXd c = Eigen::VectorXd::Zero(lq.num_parameters());
    SolverSummary summary;
    ocp::Minimize(Options(Method::kNewtonCg, 1e-10), &lq, &c, &summary);
    Report(kind == ControlBasis::kPiecewiseConstant ? "LQ with active bounds, graded PC N=60"
                                                    : "LQ with active bounds, graded PL N=60",
           summary);
    EXPECT_EQ(summary.termination_type, TerminationType::kConverged) << summary.message;
    EXPECT_LT((c - star).lpNorm<Eigen::Infinity>(), kOptimumTolerance);
    EXPECT_LE(summary.num_evaluations, 60);
  }
}

// The measurement behind the choice of method: evaluations (each one forward + one backward
// solve) to the default relative stationarity 1e-6. The PD-2-like rod (docs/catalogue.md data, 50
// intervals) is mildly nonlinear, like the catalogue problems; the swing from the bottom to the
// top (q: 0 -> pi in 3 s) is strongly nonlinear.
TEST(NewtonCg, EveryMethodSolvesThePdLikeRodWithinFifteenEvaluations) {
  for (Method method : {Method::kLbfgs, Method::kNewtonCg, Method::kSweep}) {
    PendulumObjective rod = MakePdLikeRod(50);
    Eigen::VectorXd c = Eigen::VectorXd::Zero(rod.num_parameters());
    SolverOptions options;
    options.method = method;
    SolverSummary summary;
    ocp::Minimize(options, &rod, &c, &summary);
    Report("PD-like rod PC N=50 (defaults)", summary);
    EXPECT_EQ(summary.termination_type, TerminationType::kConverged) << summary.message;
    EXPECT_LE(summary.final_relative_gradient_norm, options.gradient_tolerance);
    EXPECT_LE(summary.num_evaluations, 15) << ocp::MethodName(method);
  }
}

TEST(NewtonCg, SolvesTheStronglyNonlinearSwing) {
  long evaluations[2];
  for (int i = 0; i < 2; ++i) {
    PendulumObjective pendulum = MakePendulum(50);
    Eigen::VectorXd c = Eigen::VectorXd::Zero(pendulum.num_parameters());
    SolverOptions options;
    options.method = i == 0 ? Method::kLbfgs : Method::kNewtonCg;
    SolverSummary summary;
    ocp::Minimize(options, &pendulum, &c, &summary);
    Report("pendulum swing-up PC N=50 (defaults)", summary);
    EXPECT_EQ(summary.termination_type, TerminationType::kConverged) << summary.message;
    evaluations[i] = summary.num_evaluations;
  }
  EXPECT_LE(evaluations[0], 60);
  EXPECT_LE(evaluations[1], 60);
}

TEST(NewtonCg, FailureAtTheInitialPointIsReported) {
  LqObjective lq = MakeLq(ControlBasis::kPiecewiseConstant, 10);
  FailingObjective failing(&lq, 1.0);
  Eigen::VectorXd c = Eigen::VectorXd::Constant(lq.num_parameters(), 2.0);
  SolverSummary summary;
  ocp::Minimize(Options(Method::kNewtonCg, 1e-8), &failing, &c, &summary);
  EXPECT_EQ(summary.termination_type, TerminationType::kEvaluationFailure);
  EXPECT_NE(summary.message.find("integration failed"), std::string::npos) << summary.message;
}

}  // namespace
}  // namespace ocp_test
