// MP-3c acceptance (issue 15; labelled slow in ctest): problems/mp-3c.yaml solved by IPOPT
// against the independent minimal-coordinate collocation reference
// (problems/reference/constrained_references.h): J to 1e-5 relative, the terminal equalities to
// 1e-8, the shoulder force within 1e-5 F_max of its bound on a fine re-simulated grid of 2001
// points (not only at the constraint's grid points), u within 1e-3 max |u_ref| at the
// reference's sample times (all away from the arc's end).
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "apps/loaded_problem.h"
#include "ocp/adjoint/augmented_system.h"
#include "ocp/objective/ocp_objective.h"
#include "ocp/solve.h"
#include "problems/reference/constrained_references.h"

namespace apps {
namespace {

TEST(Mp3c, IpoptAgreesWithTheCollocationReference) {
  const problems::ConstrainedReference* ref = problems::FindConstrainedReference("MP-3c");
  ASSERT_NE(ref, nullptr);
  const LoadedProblem lp = LoadProblem(std::string(DMOC_SOURCE_DIR) + "/problems/mp-3c.yaml", {});
  ocp::SolverSummary s;
  ocp::Solution sol;
  ocp::Solve(lp.spec.solver.options, lp.problem, OutputTimes(lp), Eigen::VectorXd(), &s, &sol);
  ASSERT_TRUE(sol.ok) << sol.message;
  EXPECT_EQ(s.termination_type, ocp::TerminationType::kConverged) << s.message;
  EXPECT_NEAR(sol.cost, ref->J, 1e-5 * ref->J);
  ASSERT_EQ(s.constraints.size(), 5u);
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(s.constraints[k].value, 0.0, 1e-8) << s.constraints[k].name;
  const double f_max = 24.0;
  EXPECT_EQ(s.constraints[4].kind, "path");
  EXPECT_LE(s.constraints[4].value, f_max + 1e-8);

  // The fine grid: 2001 points, lambda from the augmented system at each.
  std::vector<double> fine(2001);
  for (size_t i = 0; i < fine.size(); ++i) fine[i] = i / 2000.0;
  ocp::OcpObjective objective(lp.problem, lp.spec.solver.options.integrator);
  dae::Trajectory tr;
  double cost = 0.0;
  std::string error;
  ASSERT_TRUE(objective.Simulate(sol.coefficients, fine, &tr, &cost, nullptr, nullptr, &error))
      << error;
  ocp::AugmentedSystem aug(*lp.problem.model);
  const ocp::PathConstraint& path = lp.problem.path_constraints[0];
  double worst = -INFINITY, worst_t = 0.0;
  for (size_t i = 0; i < fine.size(); ++i) {
    const Eigen::Index k = static_cast<Eigen::Index>(i);
    Eigen::VectorXd lambda;
    aug.Solve(tr.q.col(k), tr.v.col(k), tr.u.col(k), &lambda, nullptr);
    const double g = path.g(tr.t[i], tr.q.col(k), tr.v.col(k), lambda, tr.u.col(k), nullptr,
                            nullptr, nullptr, nullptr);
    if (g > worst) {
      worst = g;
      worst_t = tr.t[i];
    }
  }
  EXPECT_LE(worst - f_max, 1e-5 * f_max) << "at t = " << worst_t;

  // u at the reference's sample times.
  ocp::OcpObjective at_samples(lp.problem, lp.spec.solver.options.integrator);
  std::vector<double> samples(ref->t_samples, ref->t_samples + 5);
  dae::Trajectory ts;
  ASSERT_TRUE(at_samples.Simulate(sol.coefficients, samples, &ts, &cost, nullptr, nullptr, &error));
  for (int i = 0; i < 5; ++i) {
    if (std::abs(samples[i] - ref->arc_end) < 0.05) continue;
    for (int j = 0; j < 2; ++j)
      EXPECT_NEAR(ts.u(j, i), ref->u_samples[i][j], 1e-3 * ref->max_abs_u)
          << "u" << j + 1 << " at t = " << samples[i];
  }
  // The path multiplier: the grid points' multipliers sum to ~ the integral of the density.
  EXPECT_NEAR(s.constraints[4].multiplier, ref->path_multiplier_integral,
              2e-2 * ref->path_multiplier_integral);
  std::printf("MP-3c: J %.11g (ref %.11g), iterations %d, forward %d, backward %d, %.1f s, "
              "max force on the fine grid %.9g at t = %.4f, path multiplier sum %.6g (ref %.6g)\n",
              sol.cost, ref->J, s.num_iterations, s.forward_solves, s.backward_solves,
              s.total_time_seconds, worst, worst_t, s.constraints[4].multiplier,
              ref->path_multiplier_integral);
}

}  // namespace
}  // namespace apps
