// MP-3b (two-link manipulator, reaction forces in the cost, terminal penalty on all six coordinates
// and velocities) solved by ocp::Solve from u = 0, against J* of docs/catalogue.md §6 and the
// independent minimal-coordinate reference solution (problems/reference).
//
// L-BFGS needs ~100 iterations on MP-3b from u = 0 whatever N (N = 10: 105, N = 100: 120,
// 17 s when each was at rtol 1e-9): the conditioning is the problem's, not the mesh's. ocp::Solve's
// continuation (solve.h) spends most of them on 10 intervals at rtol 1e-5, then on N = 100 at
// 1e-5, and only the last ~20 at the requested 1e-9. The work is checked in IDAS steps
// (forward + backward, all stages) per step of one forward simulation of u = 0: a count, not a
// time.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "testing/catalogue_problems.h"
#include "ocp/objective/ocp_objective.h"
#include "ocp/solve.h"
#include "problems/reference/solve_reference.h"

namespace ocp {
namespace {

constexpr double kCostTolerance = 1e-5;     // relative J error
constexpr double kControlTolerance = 1e-3;  // max |u - u_ref| / max |u_ref|

SolverOptions Options() {
  SolverOptions options;  // continuation on (the defaults)
  options.method = Method::kLbfgs;
  options.integrator.rtol = 1e-9;
  options.integrator.atol = 1e-11;
  return options;
}

const problems::ReferenceSolution& Reference() {
  static const problems::ReferenceSolution ref =
      problems::SolveReference(problems::ReferenceProblem::Catalogue("MP-3b"));
  return ref;
}

struct Mp3b {
  Problem problem;
  SolverSummary summary;
  Solution solution;
  double cost_error = 0.0;
  double work = 0.0;  // IDAS steps of the solve / steps of one forward simulation of u = 0

  explicit Mp3b(ControlKind kind) {
    problem = MakeCatalogueProblem("MP-3b", kind, 100);
    const SolverOptions options = Options();
    {
      OcpObjective simulation(problem, options.integrator);
      double cost = 0.0;
      std::string error;
      EXPECT_TRUE(simulation.Evaluate(problem.InitialCoefficients(), &cost, nullptr, &error))
          << error;
      sim_steps = simulation.forward_stats().steps;
    }
    Solve(options, problem, &summary, &solution);
    EXPECT_TRUE(solution.ok) << solution.message;
    const double j_star = CatalogueReferenceCost("MP-3b");
    cost_error = (solution.cost - j_star) / j_star;
    work = static_cast<double>(solution.forward_stats.steps + solution.backward_stats.steps) /
           sim_steps;
  }
  long sim_steps = 1;
};

TEST(Manipulator, Mp3bPiecewiseLinearMatchesTheReference) {
  const problems::ReferenceSolution& ref = Reference();
  ASSERT_EQ(ref.status, problems::ReferenceStatus::kConverged) << ref.message;
  const double j_star = CatalogueReferenceCost("MP-3b");
  EXPECT_NEAR(ref.J, j_star, 1e-7);

  Mp3b mp(ControlKind::kPiecewiseLinear);
  EXPECT_EQ(mp.summary.termination_type, TerminationType::kConverged) << mp.summary.message;
  const Eigen::MatrixXd u = mp.problem.MakeParameterization().Sample(mp.solution.coefficients,
                                                                     ref.t);
  const double control_error = (u - ref.u).cwiseAbs().maxCoeff() / ref.u.cwiseAbs().maxCoeff();
  std::printf("MP-3b lbfgs PWL N=100: J = %.10f, (J - J*)/J* = %.2e, max|u - u_ref|/max|u_ref| "
              "= %.2e, work %.1f forward simulations (steps)\n  %s\n",
              mp.solution.cost, mp.cost_error, control_error, mp.work,
              mp.summary.BriefReport().c_str());
  EXPECT_GT(mp.cost_error, -1e-8);  // only from above, up to the integration error
  EXPECT_LT(mp.cost_error, 1e-6);
  EXPECT_LT(control_error, kControlTolerance);
  // Measured: 44.9 (mesh and accuracy continuation off: 180; accuracy only: 84).
  EXPECT_LT(mp.work, 60.0);
}

// Piecewise constant, N = 100, misses even 1e-5 on MP-3b (PD-2b: 6.7e-6).
TEST(Manipulator, Mp3bPiecewiseConstantMissesTheCostToleranceAtN100) {
  Mp3b mp(ControlKind::kPiecewiseConstant);
  std::printf("MP-3b lbfgs PWC N=100: J = %.10f, (J - J*)/J* = %.2e, work %.1f forward "
              "simulations (steps)\n  %s\n",
              mp.solution.cost, mp.cost_error, mp.work, mp.summary.BriefReport().c_str());
  EXPECT_GT(mp.cost_error, kCostTolerance);
  EXPECT_LT(mp.cost_error, 1e-3);
}

}  // namespace
}  // namespace ocp
