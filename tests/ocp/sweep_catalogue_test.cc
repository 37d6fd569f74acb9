// Suh's forward-backward sweep (Method::kSweep, with its default Anderson acceleration and adaptive
// relaxation) on the catalogue problems the plain sweep could not solve to the acceptance
// tolerances, from the problems' own initial guess u = 0: PD-2b and MP-3b, piecewise linear,
// N = 100, against J* of docs/catalogue.md §6 and the independent minimal-coordinate reference
// solution (problems/reference), as tests/ocp/pd_test.cc and tests/ocp/mp_test.cc do for
// L-BFGS. u is compared over the whole horizon on the reference grid.
#include <cmath>
#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include "testing/catalogue_problems.h"
#include "ocp/solve.h"
#include "problems/reference/solve_reference.h"

namespace ocp {
namespace {

constexpr double kCostTolerance = 1e-5;     // relative J error, acceptance
constexpr double kControlTolerance = 1e-3;  // max |u - u_ref| / max |u_ref|

struct Case {
  const char* id;
  double gradient_tolerance;
};

class SweepCatalogue : public ::testing::TestWithParam<Case> {};

TEST_P(SweepCatalogue, PiecewiseLinearN100MeetsTheAcceptanceTolerances) {
  const Case& c = GetParam();
  const problems::ReferenceSolution ref =
      problems::SolveReference(problems::ReferenceProblem::Catalogue(c.id));
  ASSERT_EQ(ref.status, problems::ReferenceStatus::kConverged) << ref.message;
  const double j_star = CatalogueReferenceCost(c.id);
  EXPECT_NEAR(ref.J, j_star, 1e-7 * j_star);

  const Problem problem = MakeCatalogueProblem(c.id, ControlKind::kPiecewiseLinear, 100);
  SolverOptions options;
  options.method = Method::kSweep;
  options.integrator.rtol = 1e-9;
  options.integrator.atol = 1e-11;
  options.gradient_tolerance = c.gradient_tolerance;
  SolverSummary summary;
  Solution solution;
  Solve(options, problem, &summary, &solution);
  ASSERT_TRUE(solution.ok) << solution.message;
  EXPECT_EQ(summary.termination_type, TerminationType::kConverged) << summary.message;

  const double cost_error = (solution.cost - j_star) / j_star;
  const Eigen::MatrixXd u = problem.MakeParameterization().Sample(solution.coefficients, ref.t);
  const double control_error = (u - ref.u).cwiseAbs().maxCoeff() / ref.u.cwiseAbs().maxCoeff();
  std::printf("%s sweep PWL N=100: J = %.10f, (J - J*)/J* = %.2e, max|u - u_ref|/max|u_ref| = "
              "%.2e\n  %s\n  forward/backward solves %ld/%ld, %.2f s\n",
              c.id, solution.cost, cost_error, control_error, summary.BriefReport().c_str(),
              summary.forward_solves, summary.backward_solves, summary.total_time_seconds);
  EXPECT_LT(std::abs(cost_error), kCostTolerance);
  EXPECT_LT(control_error, kControlTolerance);
  // One forward and one backward solve per trial, none wasted on a cost-only evaluation.
  EXPECT_EQ(summary.forward_solves, summary.num_evaluations);
  EXPECT_EQ(summary.backward_solves, summary.num_evaluations);
}

INSTANTIATE_TEST_SUITE_P(Problems, SweepCatalogue,
                         ::testing::Values(Case{"PD-2b", 1e-8}, Case{"MP-3b", 1e-7}),
                         [](const ::testing::TestParamInfo<Case>& info) {
                           std::string name = info.param.id;
                           name.erase(name.find('-'), 1);
                           return name;
                         });

}  // namespace
}  // namespace ocp
