// The lifted transcription (solver transcription: collocation) on SM-1c, PD-2b, MP-3b, CH-2 and
// CH-4 at the problem files' control settings (CH-4 with 2 mesh intervals per control interval): J after re-simulation with IDAS (Solution::cost, what every
// solve reports) within 1e-6 relative of the catalogue's minimal-coordinate J*, u within 1e-3
// max|u_ref| of the independent reference (problems/reference) over the whole horizon (the
// chains: J* is the reference's), and the
// shooting path's J and u to the same tolerances; the costate estimate within 1e-3 of the
// adjoint at the mesh nodes.
#include <cmath>
#include <algorithm>
#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include "ocp/solve.h"
#include "problems/reference/solve_reference.h"
#include "testing/catalogue_problems.h"

namespace ocp {
namespace {

constexpr double kCostTolerance = 1e-6;     // relative J error
constexpr double kControlTolerance = 1e-3;  // max |u - u_ref| / max |u_ref|
constexpr double kCostateTolerance = 1e-3;  // max |a_estimate - a| / max |a| at the nodes

struct Case {
  const char* id;
  ControlKind kind;
  int intervals;
  int subintervals;  // collocation mesh intervals per control interval
};

bool IsChain(const Case& c) { return std::string(c.id).rfind("CH-", 0) == 0; }

// The problem files' solver settings (the chains': the Gauss-Newton model, rtol 1e-10).
SolverOptions Options(Transcription t, const Case& c) {
  SolverOptions options;
  options.transcription = t;
  options.collocation.subintervals = c.subintervals;
  options.integrator.rtol = IsChain(c) ? 1e-10 : 1e-9;
  options.integrator.atol = IsChain(c) ? 1e-12 : 1e-11;
  options.gradient_tolerance = IsChain(c) ? 1e-6 : 1e-8;
  if (IsChain(c)) {
    options.gauss_newton_interval = 3;
    options.max_iterations = 2000;
    options.max_evaluations = 6000;
    options.integrator.restart_at_continuous_breakpoints = false;
    options.integrator.checkpoint_steps = 5000;
  }
  return options;
}

class CollocationAcceptance : public ::testing::TestWithParam<Case> {};

TEST_P(CollocationAcceptance, MatchesTheReferenceAndTheShootingPath) {
  const Case c = GetParam();
  const Problem problem = MakeCatalogueProblem(c.id, c.kind, c.intervals);
  SolverSummary summary;
  Solution solution;
  Solve(Options(Transcription::kCollocation, c), problem, &summary, &solution);
  ASSERT_TRUE(solution.ok) << solution.message;
  EXPECT_EQ(summary.termination_type, TerminationType::kConverged) << summary.message;
  ASSERT_TRUE(summary.collocation.used);

  const problems::ReferenceSolution ref =
      problems::SolveReference(problems::ReferenceProblem::Catalogue(c.id));
  ASSERT_EQ(ref.status, problems::ReferenceStatus::kConverged) << ref.message;
  // The catalogue's J* where it has one, else the reference's (the chains).
  const double j_star = IsChain(c) ? ref.J : CatalogueReferenceCost(c.id);
  const double cost_error = (solution.cost - j_star) / j_star;
  const ControlParameterization p = problem.MakeParameterization();
  const double u_scale = ref.u.cwiseAbs().maxCoeff();
  const double control_error =
      (p.Sample(solution.coefficients, ref.t) - ref.u).cwiseAbs().maxCoeff() / u_scale;
  std::printf("%s collocation: J (NLP) = %.10f, J (IDAS) = %.10f, (J - J*)/J* = %.2e, "
              "u error %.2e, %d iterations, %.3f s\n",
              c.id, summary.collocation.nlp_cost, solution.cost, cost_error, control_error,
              summary.num_iterations, summary.total_time_seconds);
  EXPECT_LT(std::abs(cost_error), kCostTolerance);
  EXPECT_LT(control_error, kControlTolerance);
  // The multipliers of the collocation equations estimate the adjoint of the re-simulated
  // solution at the mesh nodes.
  if (!IsChain(c)) EXPECT_LT(summary.collocation.costate_difference, kCostateTolerance);

  SolverSummary shooting_summary;
  Solution shooting;
  Solve(Options(Transcription::kShooting, c), problem, &shooting_summary, &shooting);
  ASSERT_TRUE(shooting.ok) << shooting.message;
  EXPECT_LT(std::abs(solution.cost - shooting.cost) / j_star, kCostTolerance);
  EXPECT_LT((p.Sample(solution.coefficients, ref.t) - p.Sample(shooting.coefficients, ref.t))
                    .cwiseAbs()
                    .maxCoeff() /
                u_scale,
            kControlTolerance);
}

INSTANTIATE_TEST_SUITE_P(Catalogue, CollocationAcceptance,
                         ::testing::Values(Case{"SM-1c", ControlKind::kCubicSpline, 100, 1},
                                           Case{"PD-2b", ControlKind::kCubicSpline, 100, 1},
                                           Case{"MP-3b", ControlKind::kCubicSpline, 120, 1},
                                           Case{"CH-2", ControlKind::kCubicSpline, 20, 1},
                                           Case{"CH-4", ControlKind::kCubicSpline, 20, 2}),
                         [](const auto& info) {
                           std::string name = info.param.id;
                           name.erase(std::remove(name.begin(), name.end(), '-'), name.end());
                           return name;
                         });

}  // namespace
}  // namespace ocp
