// Suh's forward-backward sweep (ocp/minimizers/sweep.h) on the analytic objectives.
#include "ocp/minimizers/sweep.h"

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>

#include <Eigen/Eigenvalues>

#include <gtest/gtest.h>

#include "analytic_objectives.h"
#include "common/deadline.h"
#include "common/input_error.h"
#include "ocp/minimizers/minimize.h"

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

// The original sweep: fixed omega, only halved, no acceleration.
SolverOptions PlainSweepOptions(double gradient_tolerance) {
  SolverOptions options = SweepOptions(gradient_tolerance);
  options.sweep_anderson_memory = 0;
  options.sweep_adaptive_relaxation = false;
  return options;
}

// J = 1/2 c^T H c - b^T c on a uniform piecewise-linear basis with H = G + alpha K, K the
// stiffness matrix (integral phi_k' phi_l' dt): the L2 Hessian G^-1 H has eigenvalues from
// about 1 to 1 + 12 alpha / h^2 (J penalises u'^2), a condition number of ~ 1 + 12 alpha / h^2
// for the sweep to contract through.
class SmoothingQuadratic : public CountingObjective {
 public:
  SmoothingQuadratic(int intervals, double alpha)
      : CountingObjective(intervals + 1),
        basis_(ControlBasis::kPiecewiseLinear, intervals, 1.0) {
    const int n = intervals + 1;
    Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n, n);
    for (int k = 0; k < intervals; ++k) {
      const double h = basis_.nodes[k + 1] - basis_.nodes[k];
      K(k, k) += 1.0 / h;
      K(k + 1, k + 1) += 1.0 / h;
      K(k, k + 1) -= 1.0 / h;
      K(k + 1, k) -= 1.0 / h;
    }
    hessian_ = basis_.gram + alpha * K;
    b_ = basis_.Moments(1.0, -2.0);  // u* ~ 1 - 2 t, smoothed
  }
  Eigen::VectorXd Solution() const { return hessian_.ldlt().solve(b_); }
  Eigen::VectorXd ApplyInverseGram(const Eigen::VectorXd& v) const override {
    return basis_.gram_llt.solve(v);
  }
  double ConditionNumber() const {
    const Eigen::VectorXd lambda =
        Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd>(hessian_, basis_.gram,
                                                                  Eigen::EigenvaluesOnly)
            .eigenvalues();
    return lambda.maxCoeff() / lambda.minCoeff();
  }

 protected:
  bool Compute(const Eigen::VectorXd& c, double* cost, Eigen::VectorXd* gradient,
               std::string*) override {
    *cost = 0.5 * c.dot(hessian_ * c) - b_.dot(c);
    if (gradient) *gradient = hessian_ * c - b_;
    return true;
  }

 private:
  ControlBasis basis_;
  Eigen::MatrixXd hessian_;
  Eigen::VectorXd b_;
};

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
  // From c = 0 the update c <- c - G^-1 dJ/dc with omega = 1 gives c_1 = -G^-1 g(0) exactly
  // (no history yet, and max |G^-1 g(0)| < 1 leaves the adaptive first omega at 1).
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
  // safeguard of the plain sweep halves omega until it contracts, and it still converges.
  LqObjective lq = MakeLq(ControlBasis::kPiecewiseConstant, 40, 10.0);
  const Eigen::VectorXd star = lq.UnconstrainedSolution();
  Eigen::VectorXd c = Eigen::VectorXd::Zero(lq.num_parameters());
  SolverSummary summary;
  SolverOptions options = PlainSweepOptions(1e-8);
  options.line_search_cost_noise = 0.0;  // J is exact: no rise is noise
  ocp::Minimize(options, &lq, &c, &summary);
  Report("LQ PC N=40, weight 10", summary);
  EXPECT_EQ(summary.termination_type, TerminationType::kConverged) << summary.message;
  EXPECT_LT((c - star).lpNorm<Eigen::Infinity>(), 1e-6 * star.lpNorm<Eigen::Infinity>());
  EXPECT_LT(summary.iterations.back().step_size, 1.0);
  EXPECT_GT(summary.num_evaluations, summary.num_iterations);  // rejected trials
  for (size_t i = 1; i < summary.iterations.size(); ++i)
    EXPECT_LE(summary.iterations[i].cost, summary.iterations[i - 1].cost);
}

TEST(Sweep, PlainSweepNeedsMoreSolvesThanLbfgs) {
  // The gradient methods need far fewer state/adjoint solves than the plain sweep
  // (docs/design.md §5.3).
  long evaluations[2];
  for (int i = 0; i < 2; ++i) {
    LqObjective lq = MakeLq(ControlBasis::kPiecewiseConstant, 40, 10.0);
    Eigen::VectorXd c = Eigen::VectorXd::Zero(lq.num_parameters());
    SolverOptions options = PlainSweepOptions(1e-8);
    options.method = i == 0 ? Method::kSweep : Method::kLbfgs;
    SolverSummary summary;
    ocp::Minimize(options, &lq, &c, &summary);
    Report("LQ PC N=40, weight 10", summary);
    ASSERT_EQ(summary.termination_type, TerminationType::kConverged) << summary.message;
    evaluations[i] = summary.num_evaluations;
  }
  EXPECT_GT(evaluations[0], 3 * evaluations[1]);
}

TEST(Sweep, AndersonAccelerationNeedsFarFewerSweepsOnAnIllConditionedQuadratic) {
  // Condition number 900 of the L2 Hessian: the plain sweep (adaptive omega, so it does not
  // start from a useless omega) contracts by ~ 1 - 1/900 per sweep in the smooth modes;
  // Anderson acceleration (memory 8) combines the last sweeps like a truncated Krylov method.
  // Measured: 4083 solves plain (3351 sweeps), 496 accelerated (490). Condition number 300:
  // 1563 / 378, 3000: 7643 / 1652 (memory 8 is too short there).
  SmoothingQuadratic quadratic(50, 0.03);
  std::printf("condition number of G^-1 H: %.1f\n", quadratic.ConditionNumber());
  ASSERT_GT(quadratic.ConditionNumber(), 500.0);
  const Eigen::VectorXd star = quadratic.Solution();
  long evaluations[2];
  for (int memory : {0, 8}) {
    SolverOptions options = SweepOptions(1e-7);
    options.max_iterations = options.max_evaluations = 20000;
    options.sweep_anderson_memory = memory;
    Eigen::VectorXd c = Eigen::VectorXd::Zero(quadratic.num_parameters());
    SolverSummary summary;
    ocp::Minimize(options, &quadratic, &c, &summary);
    Report(memory == 0 ? "smoothing quadratic, plain sweep" : "smoothing quadratic, Anderson 8",
           summary);
    EXPECT_EQ(summary.termination_type, TerminationType::kConverged) << summary.message;
    EXPECT_LT((c - star).lpNorm<Eigen::Infinity>(), 1e-5 * star.lpNorm<Eigen::Infinity>());
    evaluations[memory == 0 ? 0 : 1] = summary.num_evaluations;
  }
  EXPECT_LT(5 * evaluations[1], evaluations[0]);
}

TEST(Sweep, AndersonReachesTheOptimumWhereOmegaOneOvershoots) {
  // Terminal weight 10 with omega = 1 (HalvesOmegaWhenTheCostIncreases for the plain sweep):
  // every accepted step lowers J, and the accelerated sweep needs a handful of solves.
  LqObjective lq = MakeLq(ControlBasis::kPiecewiseConstant, 40, 10.0);
  const Eigen::VectorXd star = lq.UnconstrainedSolution();
  Eigen::VectorXd c = Eigen::VectorXd::Zero(lq.num_parameters());
  SolverSummary summary;
  SolverOptions options = SweepOptions(1e-10);
  options.line_search_cost_noise = 0.0;  // J is exact: no rise is noise
  ocp::Minimize(options, &lq, &c, &summary);
  Report("LQ PC N=40, weight 10, Anderson", summary);
  EXPECT_EQ(summary.termination_type, TerminationType::kConverged) << summary.message;
  EXPECT_LT((c - star).lpNorm<Eigen::Infinity>(), 1e-8 * star.lpNorm<Eigen::Infinity>());
  EXPECT_LE(summary.num_evaluations, 10);
  for (size_t i = 1; i < summary.iterations.size(); ++i)
    EXPECT_LE(summary.iterations[i].cost, summary.iterations[i - 1].cost);
}

TEST(Sweep, AdaptiveFirstStepChangesNoCoefficientByMoreThanOne) {
  // Terminal weight 1000 from c = 0: G^-1 g(0) is in the hundreds; the first sweep with omega
  // = 1 would move u by as much. The adaptive first trial moves no coefficient by more than
  // max(1, max|c|) = 1, and the solve still converges.
  LqObjective lq = MakeLq(ControlBasis::kPiecewiseLinear, 40, 1000.0);
  Eigen::VectorXd c0 = Eigen::VectorXd::Zero(lq.num_parameters()), g0;
  double J0;
  std::string error;
  ASSERT_TRUE(lq.Evaluate(c0, &J0, &g0, &error));
  ASSERT_GT(lq.ApplyInverseGram(g0).lpNorm<Eigen::Infinity>(), 100.0);
  const Eigen::VectorXd star = lq.UnconstrainedSolution();
  Eigen::VectorXd c = c0;
  SolverSummary summary;
  ocp::Minimize(SweepOptions(1e-10), &lq, &c, &summary);
  Report("LQ PL N=40, weight 1000, Anderson", summary);
  ASSERT_GE(summary.iterations.size(), 2u);
  EXPECT_LE(summary.iterations[1].step_norm, 1.0 + 1e-12);
  EXPECT_EQ(summary.termination_type, TerminationType::kConverged) << summary.message;
  EXPECT_LT((c - star).lpNorm<Eigen::Infinity>(), 1e-6 * star.lpNorm<Eigen::Infinity>());
}

TEST(Sweep, AdaptiveRelaxationCutsOmegaByTheQuadraticModel) {
  // Terminal weight 1000, started near the optimum so the bounded first trial is omega = 1:
  // J grows along G^-1 g by a factor ~ kappa ~ 10^2..10^3. Halving needs ~ log2(kappa) trials;
  // the minimiser of the quadratic through J(0), J'(0) and J(omega) needs ~ 2.
  LqObjective lq = MakeLq(ControlBasis::kPiecewiseConstant, 40, 1000.0);
  const Eigen::VectorXd start = lq.UnconstrainedSolution() * 1.01;
  int first_trials[2];
  for (bool adaptive : {false, true}) {
    SolverOptions options = SweepOptions(1e-10);
    options.sweep_anderson_memory = 0;
    options.sweep_adaptive_relaxation = adaptive;
    options.max_iterations = 1;
    Eigen::VectorXd c = start;
    SolverSummary summary;
    ocp::Minimize(options, &lq, &c, &summary);
    ASSERT_EQ(summary.num_iterations, 1) << summary.message;
    first_trials[adaptive ? 1 : 0] = summary.iterations[1].inner_iterations;
    std::printf("adaptive %d: first sweep after %d trials, omega %.3e\n", adaptive,
                summary.iterations[1].inner_iterations, summary.iterations[1].step_size);
  }
  EXPECT_GE(first_trials[0], 6);
  EXPECT_LE(first_trials[1], 3);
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

// Every evaluation takes `seconds`; one that ends past the deadline (Objective::SetDeadline)
// fails the way OcpObjective's does.
// A manual clock (common::ScopedClock): time moves only when an evaluation "takes" its seconds,
// so the time limit is reached after a fixed number of evaluations on any machine.
std::atomic<long> g_manual_clock_ns{0};
common::TimePoint ManualNow() {
  return common::TimePoint(std::chrono::nanoseconds(g_manual_clock_ns.load()));
}

// An evaluation that takes `seconds` of the manual clock and honours the deadline as the OCP
// objective does (a cut-off evaluation fails with the forward solve's message).
class DeadlineObjective : public ocp::Objective {
 public:
  DeadlineObjective(ocp::Objective* inner, double seconds) : inner_(inner), seconds_(seconds) {}
  int num_parameters() const override { return inner_->num_parameters(); }
  Eigen::VectorXd lower_bounds() const override { return inner_->lower_bounds(); }
  Eigen::VectorXd upper_bounds() const override { return inner_->upper_bounds(); }
  Eigen::VectorXd ApplyInverseGram(const Eigen::VectorXd& b) const override {
    return inner_->ApplyInverseGram(b);
  }
  const ocp::EvaluationCounters& counters() const override { return inner_->counters(); }
  void SetDeadline(std::chrono::steady_clock::time_point deadline) override {
    deadline_ = deadline;
  }
  bool Evaluate(const Eigen::VectorXd& c, double* cost, Eigen::VectorXd* gradient,
                std::string* error) override {
    g_manual_clock_ns += static_cast<long>(seconds_ * 1e9);
    if (common::Now() > deadline_) {
      *error = "time limit reached during the forward solve";
      return false;
    }
    return inner_->Evaluate(c, cost, gradient, error);
  }

 private:
  ocp::Objective* inner_;
  double seconds_;
  std::chrono::steady_clock::time_point deadline_ = std::chrono::steady_clock::time_point::max();
};

TEST(Sweep, StopsAtTheTimeLimitInsideAnIteration) {
  // ~360 evaluations of 2 ms needed, 0.1 s allowed: the trial cut off by the deadline ends the
  // solve (kTimeLimit, last accepted point) instead of being retried with halved omegas.
  SmoothingQuadratic quadratic(50, 0.01);
  g_manual_clock_ns = 0;
  const common::ScopedClock clock(&ManualNow);
  DeadlineObjective slow(&quadratic, 0.002);
  SolverOptions options = SweepOptions(1e-7);
  options.time_limit_seconds = 0.1;
  Eigen::VectorXd c = Eigen::VectorXd::Zero(quadratic.num_parameters());
  SolverSummary summary;
  ocp::Minimize(options, &slow, &c, &summary);
  std::printf("%s\n", summary.message.c_str());
  EXPECT_EQ(summary.termination_type, TerminationType::kTimeLimit) << summary.message;
  EXPECT_LE(summary.num_failed_evaluations, 1);
  EXPECT_LT(summary.total_time_seconds, 0.1 + 0.05);
  EXPECT_TRUE(summary.IsSolutionUsable());
  EXPECT_LT(summary.final_cost, summary.initial_cost);
}

TEST(Sweep, RejectsAnOutOfRangeAndersonMemory) {
  LqObjective lq = MakeLq(ControlBasis::kPiecewiseConstant, 10, 0.5);
  Eigen::VectorXd c = Eigen::VectorXd::Zero(lq.num_parameters());
  SolverOptions options = SweepOptions(1e-8);
  options.sweep_anderson_memory = -1;
  std::string error;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("sweep_anderson_memory"), std::string::npos) << error;
  SolverSummary summary;
  EXPECT_THROW(ocp::Minimize(options, &lq, &c, &summary), common::InputError);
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
