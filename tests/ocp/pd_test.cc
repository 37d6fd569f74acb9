// PD-2b (pendulum, reaction forces in the cost, terminal penalty on all coordinates and velocities)
// solved by ocp::Solve with N = 100, against J* of docs/catalogue.md §6 and the independent
// minimal-coordinate reference solution (problems/reference): J, and u(t) over the whole horizon.
// Also which control parameterisation meets which accuracy at N = 100.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "testing/catalogue_problems.h"
#include "ocp/solve.h"
#include "problems/reference/solve_reference.h"

namespace ocp {
namespace {

constexpr double kCostTolerance = 1e-5;       // relative J error, acceptance
constexpr double kFastCostTolerance = 1e-6;   // the project's speed goal
constexpr double kControlTolerance = 1e-3;    // max |u - u_ref| / max |u_ref|

const problems::ReferenceSolution& Reference() {
  static const problems::ReferenceSolution ref =
      problems::SolveReference(problems::ReferenceProblem::Catalogue("PD-2b"));
  return ref;
}

struct Result {
  double cost_error = 0.0;     // (J - J*) / J*
  double control_error = 0.0;  // max |u - u_ref| / max |u_ref| on the reference grid
  SolverSummary summary;
};

Result SolvePd2b(Method method, ControlKind kind) {
  const Problem problem = MakeCatalogueProblem("PD-2b", kind, 100);
  SolverOptions options;
  options.method = method;
  options.integrator.rtol = 1e-9;
  options.integrator.atol = 1e-11;
  options.gradient_tolerance = 1e-8;
  Solution solution;
  Result r;
  Solve(options, problem, &r.summary, &solution);
  EXPECT_TRUE(solution.ok) << solution.message;
  const double j_star = CatalogueReferenceCost("PD-2b");
  r.cost_error = (solution.cost - j_star) / j_star;
  const auto& ref = Reference();
  const Eigen::MatrixXd u = problem.MakeParameterization().Sample(solution.coefficients, ref.t);
  r.control_error = (u - ref.u).cwiseAbs().maxCoeff() / ref.u.cwiseAbs().maxCoeff();
  std::printf("PD-2b %s %s: J = %.10f, (J - J*)/J* = %.2e, max|u - u_ref|/max|u_ref| = %.2e\n  %s\n",
              MethodName(method), ControlKindName(kind), solution.cost, r.cost_error,
              r.control_error, r.summary.BriefReport().c_str());
  return r;
}

TEST(Pendulum, ReferenceSolutionReproducesTheCatalogue) {
  const auto& ref = Reference();
  ASSERT_EQ(ref.status, problems::ReferenceStatus::kConverged) << ref.message;
  EXPECT_NEAR(ref.J, CatalogueReferenceCost("PD-2b"), 1e-6);
}

class Pd2b : public ::testing::TestWithParam<Method> {};

// Piecewise linear, N = 100: both accuracy goals, both solvers.
TEST_P(Pd2b, PiecewiseLinearMeetsTheCostAndControlTolerances) {
  const Result r = SolvePd2b(GetParam(), ControlKind::kPiecewiseLinear);
  EXPECT_EQ(r.summary.termination_type, TerminationType::kConverged) << r.summary.message;
  EXPECT_LT(std::abs(r.cost_error), kFastCostTolerance);
  EXPECT_LT(r.control_error, kControlTolerance);
}

INSTANTIATE_TEST_SUITE_P(Solvers, Pd2b, ::testing::Values(Method::kLbfgs, Method::kSweep));

// Piecewise constant, N = 100: meets 1e-5 from above (it can only approach J* from above), not
// the 1e-6 of the speed goal; its u is a staircase, within h |u'| / 2 of u_ref.
TEST(Pendulum, PiecewiseConstantMeetsOnlyTheLooserCostTolerance) {
  const Result r = SolvePd2b(Method::kLbfgs, ControlKind::kPiecewiseConstant);
  EXPECT_GT(r.cost_error, 0.0);
  EXPECT_LT(r.cost_error, kCostTolerance);
  EXPECT_GT(r.cost_error, kFastCostTolerance);
}

// A box bound on the torque (u <= 30, below the unbounded u(0) = 49.6): the solution stays in
// the box, touches it, costs more than J*, and the L2 gradient has the KKT sign where it is
// active (dJ/dc_k <= 0 at the upper bound: lowering c_k would only increase J).
TEST(Pendulum, BoundedTorqueIsAKktPoint) {
  Problem problem = MakeCatalogueProblem("PD-2b", ControlKind::kPiecewiseLinear, 20);
  problem.control.upper = Eigen::VectorXd::Constant(1, 30.0);
  SolverOptions options;
  options.integrator.rtol = 1e-9;
  options.integrator.atol = 1e-11;
  SolverSummary summary;
  Solution solution;
  Solve(options, problem, &summary, &solution);
  ASSERT_TRUE(solution.ok) << solution.message;
  std::printf("PD-2b, u <= 30: %s\n", summary.BriefReport().c_str());
  EXPECT_TRUE(summary.bounded);
  EXPECT_LE(solution.coefficients.maxCoeff(), 30.0);
  EXPECT_NEAR(solution.coefficients.maxCoeff(), 30.0, 1e-12);
  EXPECT_GT(solution.cost, CatalogueReferenceCost("PD-2b"));
  for (int k = 0; k < solution.coefficients.size(); ++k) {
    if (solution.coefficients[k] >= 30.0 - 1e-12) {
      EXPECT_LE(solution.gradient[k], 1e-6 * std::abs(solution.cost)) << "k = " << k;
    } else {
      EXPECT_LT(std::abs(solution.gradient[k]), 1e-3) << "k = " << k;
    }
  }
}

}  // namespace
}  // namespace ocp
