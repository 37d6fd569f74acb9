// Projected L-BFGS (ocp/minimizers/lbfgs.h) and its line searches on analytic objectives with known
// minimisers: LQ control (unconstrained and with active bounds), Rosenbrock, an objective that
// fails to evaluate in part of the space. Evaluation counts are printed for the report.
#include "ocp/minimizers/lbfgs.h"

#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "analytic_objectives.h"
#include "common/input_error.h"
#include "ocp/minimizers/minimize.h"
#include "ocp/minimizers/projected_line_search.h"
#include "ocp/minimizers/wolfe_line_search.h"

namespace ocp_test {
namespace {

using ocp::Method;
using ocp::SolverOptions;
using ocp::SolverSummary;
using ocp::TerminationType;

// A known optimum reached by an iterative method with gradient_tolerance 1e-10.
constexpr double kOptimumTolerance = 1e-6;

LqObjective MakeLq(ControlBasis::Kind kind, int intervals, double grading = 1.0) {
  return LqObjective(ControlBasis(kind, intervals, 1.0, grading), 100.0, Eigen::Vector2d(0, 0),
                     Eigen::Vector2d(1.0, 0.0));
}

SolverOptions Tight(Method method = Method::kLbfgs) {
  SolverOptions options;
  options.method = method;
  options.gradient_tolerance = 1e-10;
  options.cost_tolerance = 0.0;
  return options;
}

void Report(const char* what, const SolverSummary& s) {
  std::printf("[counts] %-44s %-10s iterations %3d evaluations %4ld (gradients %4ld)\n", what,
              ocp::MethodName(s.method), s.num_iterations, s.num_evaluations,
              s.num_gradient_evaluations);
}

TEST(WolfeLineSearch, FindsAStrongWolfePointOfAQuartic) {
  // phi(t) = (t - 3)^4 / 4 - 3 t: phi'(0) = -27 - 3 = -30 < 0, minimiser where (t-3)^3 = 3.
  auto phi = [](double t, double* f, double* df, std::string*) {
    *f = std::pow(t - 3.0, 4) / 4.0 - 3.0 * t;
    *df = std::pow(t - 3.0, 3) - 3.0;
    return true;
  };
  double f0, d0;
  phi(0.0, &f0, &d0, nullptr);
  ocp::WolfeLineSearchOptions options;
  options.curvature = 0.1;
  const ocp::LineSearchResult r = ocp::WolfeLineSearch(phi, f0, d0, 0.01, options);
  ASSERT_EQ(r.status, ocp::LineSearchStatus::kWolfe) << r.message;
  EXPECT_LE(r.value, f0 + options.sufficient_decrease * r.step * d0);
  EXPECT_LE(std::abs(r.derivative), -options.curvature * d0);
  EXPECT_LE(r.evaluations, 8);
}

TEST(WolfeLineSearch, AFailedTrialShrinksTheStep) {
  // phi(t) = (t - 1)^2 is undefined for t > 1.5; the first trial t = 4 fails.
  int failures = 0;
  auto phi = [&](double t, double* f, double* df, std::string* error) {
    if (t > 1.5) {
      ++failures;
      *error = "undefined";
      return false;
    }
    *f = (t - 1.0) * (t - 1.0);
    *df = 2.0 * (t - 1.0);
    return true;
  };
  const ocp::LineSearchResult r = ocp::WolfeLineSearch(phi, 1.0, -2.0, 4.0, {});
  ASSERT_EQ(r.status, ocp::LineSearchStatus::kWolfe) << r.message;
  EXPECT_GE(failures, 1);
  EXPECT_EQ(r.failed_evaluations, failures);
  EXPECT_LE(r.step, 1.5);
  EXPECT_LE(r.value, 1.0 - 1e-4 * 2.0 * r.step);
}

TEST(WolfeLineSearch, EveryTrialFailingIsAnEvaluationFailure) {
  auto phi = [](double, double*, double*, std::string* error) {
    *error = "integrator gave up";
    return false;
  };
  ocp::WolfeLineSearchOptions options;
  options.max_evaluations = 5;
  const ocp::LineSearchResult r = ocp::WolfeLineSearch(phi, 1.0, -1.0, 1.0, options);
  EXPECT_EQ(r.status, ocp::LineSearchStatus::kEvaluationFailure);
  EXPECT_EQ(r.evaluations, 5);
  EXPECT_EQ(r.step, 0.0);
  EXPECT_EQ(r.message, "integrator gave up");
}

TEST(WolfeLineSearch, CubicMinimizerIsExactForACubic) {
  // f(t) = t^3 - 3 t has its local minimum at t = 1; data at t = 0 and t = 2.
  EXPECT_NEAR(ocp::CubicMinimizer(0.0, 0.0, -3.0, 2.0, 2.0, 9.0), 1.0, 1e-14);
  EXPECT_NEAR(ocp::CubicMinimizer(2.0, 2.0, 9.0, 0.0, 0.0, -3.0), 1.0, 1e-14);
}

TEST(ProjectedArcSearch, BacktracksToTheArmijoPoint) {
  // phi(t) = (t - 0.1)^2 - 0.01 with linear change -0.2 t: t = 1 is too far.
  auto phi = [](double t, double* f, double* linear, std::string*) {
    *f = (t - 0.1) * (t - 0.1) - 0.01;
    *linear = -0.2 * t;
    return true;
  };
  const ocp::LineSearchResult r = ocp::ProjectedArcSearch(phi, 0.0, 1.0, 1e-4, 20);
  ASSERT_EQ(r.status, ocp::LineSearchStatus::kSufficientDecrease);
  EXPECT_LT(r.step, 0.2);
  EXPECT_LT(r.value, 0.0);
  EXPECT_LE(r.evaluations, 3);  // the quadratic model is exact here: one backtrack
}

TEST(Lbfgsb, ReachesTheLqOptimum) {
  LqObjective lq = MakeLq(ControlBasis::kPiecewiseConstant, 50);
  const Eigen::VectorXd star = lq.UnconstrainedSolution();
  Eigen::VectorXd c = Eigen::VectorXd::Zero(lq.num_parameters());
  SolverSummary summary;
  ocp::Minimize(Tight(), &lq, &c, &summary);
  Report("LQ piecewise constant N=50", summary);
  EXPECT_EQ(summary.termination_type, TerminationType::kConverged) << summary.message;
  EXPECT_LT((c - star).lpNorm<Eigen::Infinity>(), kOptimumTolerance * star.lpNorm<Eigen::Infinity>());
  EXPECT_EQ(summary.forward_solves, summary.num_evaluations);
  EXPECT_EQ(summary.backward_solves, summary.num_gradient_evaluations);
  // G^-1 H = I + rank 2: a quasi-Newton method in the G metric needs a handful of steps.
  EXPECT_LE(summary.num_evaluations, 8);
}

// The G^-1 initial Hessian makes the iteration count a property of the continuous problem:
// graded grids (last interval 20 times the first) with the piecewise-linear basis, whose Gram
// matrix is not diagonal, N = 50 and N = 400.
TEST(Lbfgsb, IterationCountDoesNotGrowWithTheNumberOfIntervals) {
  int iterations[2];
  const int sizes[2] = {50, 400};
  for (int i = 0; i < 2; ++i) {
    LqObjective lq = MakeLq(ControlBasis::kPiecewiseLinear, sizes[i], 20.0);
    const Eigen::VectorXd star = lq.UnconstrainedSolution();
    Eigen::VectorXd c = Eigen::VectorXd::Zero(lq.num_parameters());
    SolverSummary summary;
    ocp::Minimize(Tight(), &lq, &c, &summary);
    Report(sizes[i] == 50 ? "LQ graded PL N=50" : "LQ graded PL N=400", summary);
    ASSERT_EQ(summary.termination_type, TerminationType::kConverged) << summary.message;
    EXPECT_LT((c - star).lpNorm<Eigen::Infinity>(),
              kOptimumTolerance * star.lpNorm<Eigen::Infinity>());
    iterations[i] = summary.num_iterations;
  }
  EXPECT_LE(std::abs(iterations[1] - iterations[0]), 2);
}

// Same problem with the Euclidean metric (G^-1 replaced by the identity): the quasi-Newton
// model has to learn the mesh, and the count grows with N. Shows what the metric buys.
class EuclideanMetric : public ocp::Objective {
 public:
  explicit EuclideanMetric(ocp::Objective* inner) : inner_(inner) {}
  int num_parameters() const override { return inner_->num_parameters(); }
  Eigen::VectorXd lower_bounds() const override { return inner_->lower_bounds(); }
  Eigen::VectorXd upper_bounds() const override { return inner_->upper_bounds(); }
  const ocp::EvaluationCounters& counters() const override { return inner_->counters(); }
  Eigen::VectorXd ApplyInverseGram(const Eigen::VectorXd& v) const override { return v; }
  bool Evaluate(const Eigen::VectorXd& c, double* f, Eigen::VectorXd* g, std::string* e) override {
    return inner_->Evaluate(c, f, g, e);
  }

 private:
  ocp::Objective* inner_;
};

TEST(Lbfgsb, EuclideanMetricNeedsMoreIterationsOnFineGradedGrids) {
  int with_metric = 0, without_metric = 0;
  for (int euclidean = 0; euclidean < 2; ++euclidean) {
    LqObjective lq = MakeLq(ControlBasis::kPiecewiseLinear, 400, 20.0);
    EuclideanMetric plain(&lq);
    ocp::Objective* objective = euclidean ? static_cast<ocp::Objective*>(&plain) : &lq;
    Eigen::VectorXd c = Eigen::VectorXd::Zero(lq.num_parameters());
    SolverSummary summary;
    SolverOptions options = Tight();
    options.gradient_tolerance = 1e-8;
    options.max_iterations = 2000;
    ocp::Minimize(options, objective, &c, &summary);
    Report(euclidean ? "LQ graded PL N=400, Euclidean metric" : "LQ graded PL N=400, G metric",
           summary);
    (euclidean ? without_metric : with_metric) = summary.num_iterations;
  }
  EXPECT_GT(without_metric, 2 * with_metric);
}

TEST(Lbfgsb, ReachesTheRosenbrockMinimum) {
  RosenbrockObjective rosenbrock(2);
  Eigen::VectorXd c(2);
  c << -1.2, 1.0;
  SolverSummary summary;
  ocp::Minimize(Tight(), &rosenbrock, &c, &summary);
  Report("Rosenbrock 2-d from (-1.2, 1)", summary);
  EXPECT_EQ(summary.termination_type, TerminationType::kConverged) << summary.message;
  EXPECT_LT((c - Eigen::Vector2d(1, 1)).norm(), kOptimumTolerance);
  EXPECT_LE(summary.num_evaluations, 60);
}

TEST(Lbfgsb, FindsAnOptimumWithActiveBounds) {
  LqObjective lq = MakeLq(ControlBasis::kPiecewiseConstant, 60);
  const Eigen::VectorXd star = lq.PlaceBoundedSolution(1.5, -1.0, 1.0);
  int active = 0;
  for (int k = 0; k < star.size(); ++k) active += std::abs(star[k]) == 1.0;
  ASSERT_GT(active, 20);
  Eigen::VectorXd c = Eigen::VectorXd::Zero(lq.num_parameters());
  SolverSummary summary;
  ocp::Minimize(Tight(), &lq, &c, &summary);
  Report("LQ with active bounds, PC N=60", summary);
  EXPECT_EQ(summary.termination_type, TerminationType::kConverged) << summary.message;
  EXPECT_TRUE(summary.bounded);
  EXPECT_LT((c - star).lpNorm<Eigen::Infinity>(), kOptimumTolerance);
  for (int k = 0; k < star.size(); ++k) {
    if (std::abs(star[k]) == 1.0) {
      EXPECT_EQ(c[k], star[k]) << "coefficient " << k;
    }
  }
  EXPECT_LE(summary.num_evaluations, 40);
}

TEST(Lbfgsb, BoundedPiecewiseLinear) {
  LqObjective lq = MakeLq(ControlBasis::kPiecewiseLinear, 60, 5.0);
  const Eigen::VectorXd star = lq.PlaceBoundedSolution(1.5, -1.0, 1.0);
  Eigen::VectorXd c = Eigen::VectorXd::Zero(lq.num_parameters());
  SolverSummary summary;
  ocp::Minimize(Tight(), &lq, &c, &summary);
  Report("LQ with active bounds, graded PL N=60", summary);
  EXPECT_EQ(summary.termination_type, TerminationType::kConverged) << summary.message;
  EXPECT_LT((c - star).lpNorm<Eigen::Infinity>(), kOptimumTolerance);
}

TEST(Lbfgsb, StepsAroundARegionWhereEvaluationFails) {
  // The first steepest-descent direction ~ (1 - t) raises the mean of u; evaluation fails once
  // the mean exceeds 0.6, which the first trial step (mean 0.87) does; the line minimum has mean
  // 0.46. The optimum (u ~ 6 - 12 t) has mean
  // ~ 0 and is reached all the same.
  LqObjective lq = MakeLq(ControlBasis::kPiecewiseConstant, 40);
  const Eigen::VectorXd star = lq.UnconstrainedSolution();
  ASSERT_LT(star.mean(), 0.1);
  FailingObjective failing(&lq, 0.6, FailingObjective::Mean);
  Eigen::VectorXd c = Eigen::VectorXd::Zero(lq.num_parameters());
  SolverSummary summary;
  ocp::Minimize(Tight(), &failing, &c, &summary);
  Report("LQ PC N=40, fails for mean(c) > 0.6", summary);
  EXPECT_EQ(summary.termination_type, TerminationType::kConverged) << summary.message;
  EXPECT_GE(summary.num_failed_evaluations, 1);
  EXPECT_EQ(summary.num_failed_evaluations, failing.failures);
  EXPECT_LT((c - star).lpNorm<Eigen::Infinity>(), kOptimumTolerance * star.lpNorm<Eigen::Infinity>());
}

TEST(Lbfgsb, FailureAtTheInitialPointIsReported) {
  LqObjective lq = MakeLq(ControlBasis::kPiecewiseConstant, 10);
  FailingObjective failing(&lq, 1.0);
  Eigen::VectorXd c = Eigen::VectorXd::Constant(lq.num_parameters(), 2.0);
  SolverSummary summary;
  ocp::Minimize(Tight(), &failing, &c, &summary);
  EXPECT_EQ(summary.termination_type, TerminationType::kEvaluationFailure);
  EXPECT_NE(summary.message.find("integration failed"), std::string::npos) << summary.message;
  EXPECT_FALSE(summary.IsSolutionUsable());
  EXPECT_TRUE(summary.iterations.empty());
  EXPECT_EQ(c, Eigen::VectorXd::Constant(lq.num_parameters(), 2.0));
}

TEST(Lbfgsb, MaxIterationsIsNoConvergence) {
  RosenbrockObjective rosenbrock(2);
  Eigen::VectorXd c(2);
  c << -1.2, 1.0;
  SolverOptions options = Tight();
  options.max_iterations = 3;
  SolverSummary summary;
  ocp::Minimize(options, &rosenbrock, &c, &summary);
  EXPECT_EQ(summary.termination_type, TerminationType::kNoConvergence);
  EXPECT_EQ(summary.num_iterations, 3);
  EXPECT_EQ(summary.iterations.size(), 4u);
  EXPECT_LT(summary.final_cost, summary.initial_cost);
  EXPECT_TRUE(summary.IsSolutionUsable());
}

TEST(Lbfgsb, MaxEvaluationsIsNoConvergence) {
  RosenbrockObjective rosenbrock(2);
  Eigen::VectorXd c(2);
  c << -1.2, 1.0;
  SolverOptions options = Tight();
  options.max_evaluations = 10;
  SolverSummary summary;
  ocp::Minimize(options, &rosenbrock, &c, &summary);
  EXPECT_EQ(summary.termination_type, TerminationType::kNoConvergence);
  EXPECT_LE(summary.num_evaluations, 10);
  EXPECT_NE(summary.message.find("max_evaluations"), std::string::npos);
}

TEST(Lbfgsb, TimeLimitStopsTheSolve) {
  RosenbrockObjective rosenbrock(2);
  Eigen::VectorXd c(2);
  c << -1.2, 1.0;
  SolverOptions options = Tight();
  options.time_limit_seconds = 1e-12;
  SolverSummary summary;
  ocp::Minimize(options, &rosenbrock, &c, &summary);
  EXPECT_EQ(summary.termination_type, TerminationType::kTimeLimit);
  EXPECT_EQ(summary.num_iterations, 0);
}

TEST(Lbfgsb, StartsFromTheProjectionOfAnInfeasiblePoint) {
  LqObjective lq = MakeLq(ControlBasis::kPiecewiseConstant, 30);
  const Eigen::VectorXd star = lq.PlaceBoundedSolution(1.5, -1.0, 1.0);
  Eigen::VectorXd c = Eigen::VectorXd::Constant(lq.num_parameters(), 5.0);
  SolverSummary summary;
  ocp::Minimize(Tight(), &lq, &c, &summary);
  EXPECT_EQ(summary.termination_type, TerminationType::kConverged) << summary.message;
  EXPECT_LT((c - star).lpNorm<Eigen::Infinity>(), kOptimumTolerance);
}

// Integration error makes J and dJ/dc inexact: relative noise 1e-9 (integration tolerances
// ~1e-9) must not stop the default solve short of its relative stationarity 1e-6.
TEST(Lbfgsb, ConvergesThroughIntegrationNoise) {
  for (Method method : {Method::kLbfgs, Method::kNewtonCg}) {
    LqObjective lq = MakeLq(ControlBasis::kPiecewiseConstant, 50);
    const Eigen::VectorXd star = lq.UnconstrainedSolution();
    Eigen::VectorXd g0;
    double J0;
    std::string error;
    lq.Evaluate(Eigen::VectorXd::Zero(lq.num_parameters()), &J0, &g0, &error);
    NoisyObjective noisy(&lq, 1e-9, g0.lpNorm<Eigen::Infinity>());
    Eigen::VectorXd c = Eigen::VectorXd::Zero(lq.num_parameters());
    SolverOptions options;
    options.method = method;
    SolverSummary summary;
    ocp::Minimize(options, &noisy, &c, &summary);
    Report("LQ PC N=50, relative noise 1e-9 (defaults)", summary);
    EXPECT_EQ(summary.termination_type, TerminationType::kConverged) << summary.message;
    EXPECT_LT((c - star).lpNorm<Eigen::Infinity>(), 1e-4 * star.lpNorm<Eigen::Infinity>());
  }
}

// Asked for more than the noise allows, the solve ends as kNoProgress at the noise floor
// instead of wandering there until max_iterations.
TEST(Lbfgsb, StopsAtTheNoiseFloorWithNoProgress) {
  LqObjective lq = MakeLq(ControlBasis::kPiecewiseConstant, 50);
  const Eigen::VectorXd star = lq.UnconstrainedSolution();
  Eigen::VectorXd g0;
  double J0;
  std::string error;
  lq.Evaluate(Eigen::VectorXd::Zero(lq.num_parameters()), &J0, &g0, &error);
  NoisyObjective noisy(&lq, 1e-9, g0.lpNorm<Eigen::Infinity>());
  Eigen::VectorXd c = Eigen::VectorXd::Zero(lq.num_parameters());
  SolverOptions options;
  options.gradient_tolerance = 1e-12;
  SolverSummary summary;
  ocp::Minimize(options, &noisy, &c, &summary);
  Report("LQ PC N=50, noise 1e-9, asked for 1e-12", summary);
  EXPECT_EQ(summary.termination_type, TerminationType::kNoProgress) << summary.message;
  EXPECT_TRUE(summary.IsSolutionUsable());
  EXPECT_LT((c - star).lpNorm<Eigen::Infinity>(), 1e-6 * star.lpNorm<Eigen::Infinity>());
  EXPECT_LE(summary.num_evaluations, 40);
}

TEST(Lbfgsb, ThePendulumSwingConverges) {
  PendulumObjective pendulum(ControlBasis(ControlBasis::kPiecewiseConstant, 50, 3.0), 4, 100.0,
                             Eigen::Vector2d(0, 0), Eigen::Vector2d(M_PI, 0.0));
  Eigen::VectorXd c = Eigen::VectorXd::Zero(pendulum.num_parameters());
  SolverSummary summary;
  SolverOptions options;  // defaults: relative stationarity 1e-6
  ocp::Minimize(options, &pendulum, &c, &summary);
  Report("pendulum swing PC N=50 (defaults)", summary);
  EXPECT_EQ(summary.termination_type, TerminationType::kConverged) << summary.message;
  EXPECT_LE(summary.final_relative_gradient_norm, options.gradient_tolerance);
}

// A solve continued from where another stopped (ocp::Solve's continuation stages) with the
// (s, y) memory of the first keeps its curvature model: fewer evaluations than starting the
// model again from the steepest-descent step.
TEST(Lbfgsb, ContinuesWithTheMemoryOfAPreviousSolve) {
  PendulumObjective pendulum(ControlBasis(ControlBasis::kPiecewiseConstant, 50, 3.0), 4, 100.0,
                             Eigen::Vector2d(0, 0), Eigen::Vector2d(M_PI, 0.0));
  SolverOptions loose;
  loose.gradient_tolerance = 1e-3;
  Eigen::VectorXd c = Eigen::VectorXd::Zero(pendulum.num_parameters());
  SolverSummary first;
  ocp::LbfgsPairs pairs;
  ocp::MinimizeLbfgs(loose, &pendulum, &c, &first, &pairs);
  ASSERT_EQ(first.termination_type, TerminationType::kConverged) << first.message;
  ASSERT_FALSE(pairs.s.empty());
  EXPECT_LE(static_cast<int>(pairs.s.size()), loose.lbfgs_memory);

  SolverOptions tight;
  tight.gradient_tolerance = 1e-8;
  Eigen::VectorXd with_memory = c, without_memory = c;
  SolverSummary warm, cold;
  ocp::MinimizeLbfgs(tight, &pendulum, &with_memory, &warm, &pairs);
  ocp::MinimizeLbfgs(tight, &pendulum, &without_memory, &cold, nullptr);
  Report("pendulum swing from 1e-3 to 1e-8, with memory", warm);
  Report("pendulum swing from 1e-3 to 1e-8, without", cold);
  EXPECT_EQ(warm.termination_type, TerminationType::kConverged) << warm.message;
  EXPECT_EQ(cold.termination_type, TerminationType::kConverged) << cold.message;
  EXPECT_LT(warm.num_evaluations, cold.num_evaluations);
}

TEST(Lbfgsb, MemoryOfTheWrongSizeIsAnInputError) {
  LqObjective lq = MakeLq(ControlBasis::kPiecewiseConstant, 10);
  Eigen::VectorXd c = Eigen::VectorXd::Zero(lq.num_parameters());
  SolverSummary summary;
  ocp::LbfgsPairs pairs;
  pairs.s.push_back(Eigen::VectorXd::Ones(lq.num_parameters() + 1));
  pairs.y.push_back(Eigen::VectorXd::Ones(lq.num_parameters() + 1));
  EXPECT_THROW(ocp::MinimizeLbfgs(Tight(), &lq, &c, &summary, &pairs), common::InputError);
  pairs.s[0] = Eigen::VectorXd::Ones(lq.num_parameters());
  pairs.y.clear();
  EXPECT_THROW(ocp::MinimizeLbfgs(Tight(), &lq, &c, &summary, &pairs), common::InputError);
}

}  // namespace
}  // namespace ocp_test
