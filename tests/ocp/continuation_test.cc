// Accuracy and mesh continuation in ocp::Solve (solve.h, SolverOptions "Accuracy
// continuation"): PD-2b (N = 100, piecewise linear, rtol 1e-9) solved with and without them must
// reach the same J, with less integration work (IDAS steps, forward + backward, over all stages:
// a count, not a time); the stages must read as one solve in the summary; the prolongation onto
// the fine grid must be exact for nested grids; and the stages must stay out of the way where
// they cannot help.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "common/input_error.h"
#include "testing/catalogue_problems.h"
#include "ocp/minimizers/lbfgs.h"
#include "ocp/solve.h"

namespace ocp {
namespace {

// continuation: accuracy continuation; mesh: mesh continuation (10 intervals) before it.
SolverOptions Pd2bOptions(bool continuation, bool mesh = false) {
  SolverOptions options;  // gradient_tolerance 1e-6, as problems/pd-2b.yaml
  options.integrator.rtol = 1e-9;
  options.integrator.atol = 1e-11;
  options.accuracy_continuation = continuation;
  options.mesh_continuation_intervals = mesh ? 10 : 0;
  return options;
}

struct SolveRun {
  SolverSummary summary;
  Solution solution;
  long steps = 0;  // IDAS steps, forward and backward, whole solve
};

SolveRun SolvePd2b(const SolverOptions& options) {
  const Problem problem = MakeCatalogueProblem("PD-2b", ControlKind::kPiecewiseLinear, 100);
  SolveRun run;
  Solve(options, problem, &run.summary, &run.solution);
  run.steps = run.solution.forward_stats.steps + run.solution.backward_stats.steps;
  std::printf("PD-2b %s, accuracy continuation %s, mesh continuation %s: J = %.10f, (J - J*)/J* = %.2e, %ld IDAS steps\n  %s\n",
              MethodName(options.method), UsesAccuracyContinuation(options) ? "on" : "off",
              UsesMeshContinuation(options, problem, false) ? "on" : "off",
              run.solution.cost,
              (run.solution.cost - CatalogueReferenceCost("PD-2b")) /
                  CatalogueReferenceCost("PD-2b"),
              run.steps, run.summary.BriefReport().c_str());
  return run;
}

const SolveRun& Plain() {
  static const SolveRun run = SolvePd2b(Pd2bOptions(false));
  return run;
}

TEST(AccuracyContinuation, ReachesTheSameCostWithLessIntegrationWork) {
  const SolveRun& plain = Plain();
  const SolveRun continued = SolvePd2b(Pd2bOptions(true));
  ASSERT_TRUE(plain.solution.ok && continued.solution.ok);
  EXPECT_EQ(continued.summary.termination_type, TerminationType::kConverged)
      << continued.summary.message;
  const double j = plain.solution.cost;
  EXPECT_LT(std::abs(continued.solution.cost - j) / j, 1e-7);
  const double j_star = CatalogueReferenceCost("PD-2b");
  EXPECT_LT(std::abs(continued.solution.cost - j_star) / j_star, 1e-6);
  // Measured: 54.9k -> 36.1k steps (0.66): the loose stage takes few steps per solve.
  EXPECT_LT(continued.steps, 0.8 * plain.steps);
}

TEST(MeshContinuation, ReachesTheSameCostWithLessIntegrationWork) {
  const SolveRun& plain = Plain();
  const SolveRun continued = SolvePd2b(Pd2bOptions(true, true));
  ASSERT_TRUE(plain.solution.ok && continued.solution.ok);
  EXPECT_EQ(continued.summary.termination_type, TerminationType::kConverged)
      << continued.summary.message;
  const double j = plain.solution.cost;
  EXPECT_LT(std::abs(continued.solution.cost - j) / j, 1e-7);
  // Measured: 54.9k -> 26.6k steps (0.48; accuracy continuation alone 36.1k).
  EXPECT_LT(continued.steps, 0.6 * plain.steps);
}

TEST(MeshContinuation, IsTheDefault) {
  const Problem problem = MakeCatalogueProblem("PD-2b", ControlKind::kPiecewiseLinear, 100);
  SolverOptions options;
  EXPECT_TRUE(UsesMeshContinuation(options, problem, false));
  EXPECT_FALSE(UsesMeshContinuation(options, problem, true));  // a warm start
  SolverOptions off = options;
  off.mesh_continuation_intervals = 51;  // not coarse enough to pay
  EXPECT_FALSE(UsesMeshContinuation(off, problem, false));
  off = options;
  off.method = Method::kSweep;  // every method goes through the stages
  EXPECT_TRUE(UsesMeshContinuation(off, problem, false));
  off = options;
  off.gradient_tolerance = off.mesh_continuation_gradient_tolerance;
  EXPECT_FALSE(UsesMeshContinuation(off, problem, false));
}

// For nested grids the prolongation is exact: a coarse control is the same function on the fine
// grid, and the pairs keep s^T y (P^T G_fine P = G_coarse).
TEST(MeshContinuation, ProlongationKeepsControlsAndCurvature) {
  for (ControlKind kind : {ControlKind::kPiecewiseLinear, ControlKind::kPiecewiseConstant}) {
    const Problem fine = MakeCatalogueProblem("MP-3b", kind, 100);
    const Problem coarse = CoarseProblem(fine, 10);
    const ControlParameterization pc = coarse.MakeParameterization();
    const ControlParameterization pf = fine.MakeParameterization();
    ASSERT_EQ(pc.intervals(), 10);
    LbfgsPairs pairs;
    for (int i = 0; i < 3; ++i) {
      pairs.s.push_back(Eigen::VectorXd::Random(pc.num_parameters()));
      pairs.y.push_back(Eigen::VectorXd::Random(pc.num_parameters()));
    }
    const Eigen::VectorXd c = pairs.s[0];
    const Eigen::VectorXd cf = ProlongCoefficients(coarse, c, fine);
    ASSERT_EQ(cf.size(), pf.num_parameters());
    std::vector<double> t;
    for (int k = 0; k <= 997; ++k) t.push_back(fine.t0 + (fine.tf - fine.t0) * k / 997.0);
    EXPECT_LT((pf.Sample(cf, t) - pc.Sample(c, t)).cwiseAbs().maxCoeff(), 1e-12)
        << ControlKindName(kind);
    const LbfgsPairs fine_pairs = ProlongPairs(coarse, pairs, fine);
    ASSERT_EQ(fine_pairs.s.size(), 3u);
    for (int i = 0; i < 3; ++i) {
      const double sy = pairs.s[i].dot(pairs.y[i]);
      EXPECT_NEAR(fine_pairs.s[i].dot(fine_pairs.y[i]), sy, 1e-12 * (1.0 + std::abs(sy)))
          << ControlKindName(kind);
    }
  }
}

TEST(AccuracyContinuation, TheStagesReadAsOneSolve) {
  const SolveRun run = SolvePd2b(Pd2bOptions(true, true));
  const SolverSummary& s = run.summary;
  ASSERT_EQ(static_cast<int>(s.iterations.size()), s.num_iterations + 1);
  long evaluations = 0;
  for (size_t k = 0; k < s.iterations.size(); ++k) {
    EXPECT_EQ(s.iterations[k].iteration, static_cast<int>(k));
    evaluations += s.iterations[k].evaluations;
    if (k > 0) {
      EXPECT_GE(s.iterations[k].forward_solves, s.iterations[k - 1].forward_solves);
      EXPECT_GE(s.iterations[k].cumulative_time_seconds,
                s.iterations[k - 1].cumulative_time_seconds);
    }
  }
  EXPECT_EQ(evaluations, s.num_evaluations);
  EXPECT_EQ(s.iterations.back().forward_solves, s.forward_solves);
  EXPECT_EQ(s.forward_solves, s.num_evaluations);
  EXPECT_EQ(s.final_cost, s.iterations.back().cost);
  EXPECT_GE(s.total_time_seconds, s.iterations.back().cumulative_time_seconds);
}

TEST(AccuracyContinuation, NewtonCgReachesTheSameCost) {
  SolverOptions options = Pd2bOptions(true, true);
  options.method = Method::kNewtonCg;
  const SolveRun run = SolvePd2b(options);
  ASSERT_TRUE(run.solution.ok);
  EXPECT_EQ(run.summary.termination_type, TerminationType::kConverged) << run.summary.message;
  EXPECT_LT(std::abs(run.solution.cost - Plain().solution.cost) / Plain().solution.cost, 1e-7);
}

TEST(AccuracyContinuation, SharesTheIterationBudget) {
  SolverOptions options = Pd2bOptions(true, true);
  options.max_iterations = 3;  // all spent on the coarse grid: the result is prolonged
  const SolveRun run = SolvePd2b(options);
  EXPECT_EQ(run.summary.num_iterations, 3);
  EXPECT_EQ(run.summary.termination_type, TerminationType::kNoConvergence)
      << run.summary.message;
  // The message quotes the solve's budget, not the stage's remainder.
  EXPECT_NE(run.summary.message.find("max_iterations 3 "), std::string::npos)
      << run.summary.message;
  EXPECT_TRUE(run.solution.ok);
}

TEST(AccuracyContinuation, OnlyWhereItCanHelp) {
  SolverOptions options;
  options.integrator.rtol = 1e-9;
  EXPECT_TRUE(UsesAccuracyContinuation(options));
  SolverOptions off = options;
  off.accuracy_continuation = false;
  EXPECT_FALSE(UsesAccuracyContinuation(off));
  off = options;
  off.method = Method::kSweep;
  EXPECT_TRUE(UsesAccuracyContinuation(off));
  off = options;
  off.integrator.rtol = off.continuation_rtol;  // nothing looser to start with
  EXPECT_FALSE(UsesAccuracyContinuation(off));
  off = options;
  off.gradient_tolerance = off.continuation_gradient_tolerance;  // the loose stage would finish
  EXPECT_FALSE(UsesAccuracyContinuation(off));
  off = options;
  off.max_iterations = 0;
  EXPECT_FALSE(UsesAccuracyContinuation(off));
}

TEST(AccuracyContinuation, TheLooseStageKeepsTheToleranceRatios) {
  SolverOptions options;
  options.integrator.rtol = 1e-9;
  options.integrator.atol = 1e-11;
  options.line_search_cost_noise = 1e-8;
  options.continuation_rtol = 1e-5;
  options.continuation_gradient_tolerance = 2e-3;
  const SolverOptions loose = ContinuationStageOptions(options);
  EXPECT_DOUBLE_EQ(loose.integrator.rtol, 1e-5);
  EXPECT_DOUBLE_EQ(loose.integrator.atol, 1e-7);
  EXPECT_DOUBLE_EQ(loose.line_search_cost_noise, 1e-4);
  EXPECT_DOUBLE_EQ(loose.gradient_tolerance, 2e-3);
  EXPECT_TRUE(loose.IsValid(nullptr));
}

TEST(AccuracyContinuation, InvalidOptionsAreRejected) {
  SolverOptions options;
  std::string error;
  options.continuation_rtol = 0.0;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("continuation_rtol"), std::string::npos) << error;
  options.continuation_rtol = 1.0;
  EXPECT_FALSE(options.IsValid(&error));
  options = SolverOptions();
  options.continuation_gradient_tolerance = -1.0;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("continuation_gradient_tolerance"), std::string::npos) << error;
  const Problem problem = MakeCatalogueProblem("PD-2b", ControlKind::kPiecewiseLinear, 10);
  SolverSummary summary;
  Solution solution;
  EXPECT_THROW(Solve(options, problem, &summary, &solution), common::InputError);
}

}  // namespace
}  // namespace ocp
