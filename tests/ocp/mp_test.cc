// MP-3b (two-link manipulator, reaction forces in the cost, terminal penalty on all six
// coordinates and velocities) solved by ocp::Solve from u = 0, against J* of PROBLEMS.md and the
// independent minimal-coordinate reference solution (problems/reference).
//
// L-BFGS needs ~100 iterations on MP-3b from u = 0 whatever N (N = 10: 105, N = 100: 120,
// 17 s): the conditioning is the problem's, not the mesh's. So the test solves on N = 10 and
// refines: the interpolated coarse optimum starts N = 100, which then takes ~20 iterations
// (3.4 s in all instead of 17 s).
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "ocp/catalogue_problems.h"
#include "ocp/solve.h"
#include "problems/reference/solve_reference.h"

namespace ocp {
namespace {

constexpr double kCostTolerance = 1e-5;     // relative J error
constexpr double kControlTolerance = 1e-3;  // max |u - u_ref| / max |u_ref|

SolverOptions Options() {
  SolverOptions options;
  options.method = Method::kLbfgs;
  options.integrator.rtol = 1e-9;
  options.integrator.atol = 1e-11;
  return options;
}

// The reference and the N = 10 optimum, computed once per binary.
struct Coarse {
  problems::ReferenceSolution ref;
  Problem problem;
  Eigen::VectorXd coefficients;
  Coarse() {
    ref = problems::SolveReference(problems::ReferenceProblem::Catalogue("MP-3b"));
    problem = MakeCatalogueProblem("MP-3b", ControlKind::kPiecewiseLinear, 10);
    SolverSummary summary;
    Solution solution;
    Solve(Options(), problem, &summary, &solution);
    std::printf("MP-3b N=10: %s\n", summary.BriefReport().c_str());
    coefficients = solution.coefficients;
  }
};
const Coarse& CoarseSolution() {
  static const Coarse coarse;
  return coarse;
}

struct Mp3b {
  const problems::ReferenceSolution& ref = CoarseSolution().ref;
  Problem fine;
  Eigen::VectorXd warm_start;  // the N = 10 optimum on the fine grid
  SolverOptions options = Options();

  explicit Mp3b(ControlKind fine_kind) {
    fine = MakeCatalogueProblem("MP-3b", fine_kind, 100);
    const ControlParameterization pc = CoarseSolution().problem.MakeParameterization();
    const Eigen::VectorXd& c = CoarseSolution().coefficients;
    warm_start = fine.MakeParameterization().Interpolate(
        [&](double t) { return Eigen::VectorXd(pc.Sample(c, {t}).col(0)); });
  }
};

TEST(Manipulator, Mp3bPiecewiseLinearMatchesTheReference) {
  Mp3b mp(ControlKind::kPiecewiseLinear);
  const problems::ReferenceSolution& ref = mp.ref;
  ASSERT_EQ(ref.status, problems::ReferenceStatus::kConverged) << ref.message;
  const double j_star = CatalogueReferenceCost("MP-3b");
  EXPECT_NEAR(ref.J, j_star, 1e-7);

  SolverSummary summary;
  Solution solution;
  Solve(mp.options, mp.fine, DefaultOutputTimes(mp.fine), mp.warm_start, &summary, &solution);
  ASSERT_TRUE(solution.ok) << solution.message;
  EXPECT_EQ(summary.termination_type, TerminationType::kConverged) << summary.message;

  const double cost_error = (solution.cost - j_star) / j_star;
  const Eigen::MatrixXd u = mp.fine.MakeParameterization().Sample(solution.coefficients, ref.t);
  const double control_error = (u - ref.u).cwiseAbs().maxCoeff() / ref.u.cwiseAbs().maxCoeff();
  std::printf("MP-3b lbfgs PWL N=100: J = %.10f, (J - J*)/J* = %.2e, max|u - u_ref|/max|u_ref| "
              "= %.2e\n  %s\n",
              solution.cost, cost_error, control_error, summary.BriefReport().c_str());
  EXPECT_GT(cost_error, -1e-8);  // only from above, up to the integration error
  EXPECT_LT(cost_error, 1e-6);
  EXPECT_LT(control_error, kControlTolerance);
}

// Piecewise constant, N = 100, misses even 1e-5 on MP-3b (PD-2b: 6.7e-6).
TEST(Manipulator, Mp3bPiecewiseConstantMissesTheCostToleranceAtN100) {
  Mp3b mp(ControlKind::kPiecewiseConstant);
  SolverSummary summary;
  Solution solution;
  Solve(mp.options, mp.fine, DefaultOutputTimes(mp.fine), mp.warm_start, &summary, &solution);
  ASSERT_TRUE(solution.ok) << solution.message;
  const double j_star = CatalogueReferenceCost("MP-3b");
  const double cost_error = (solution.cost - j_star) / j_star;
  std::printf("MP-3b lbfgs PWC N=100: J = %.10f, (J - J*)/J* = %.2e\n  %s\n", solution.cost,
              cost_error, summary.BriefReport().c_str());
  EXPECT_GT(cost_error, kCostTolerance);
  EXPECT_LT(cost_error, 1e-3);
}

}  // namespace
}  // namespace ocp
