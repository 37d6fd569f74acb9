// MP-3c under the lifted transcription (docs/lifted-transcription.md §9): problems/mp-3c.yaml
// with `solver.transcription: collocation` (its path constraint a row at t0 and at every
// collocation point, the terminal equalities rows at the last node) against the independent
// minimal-coordinate reference (problems/reference/constrained_references.h): J of the
// re-simulated control to 1e-5 relative, the shoulder force on a fine re-simulated grid of 2001
// points within 1e-5 F_max of its bound, the terminal equalities to 1e-7, u at the reference's
// sample times within 1e-3 max |u_ref| away from the arc's ends (t = 0 and arc_end: where the
// constraint's points sit decides u there, and the two transcriptions place them differently),
// the path multiplier sum against the reference's integral of the density. The re-simulation
// runs at rtol 1e-11 (the file's 1e-9 alone leaves an integration error of 1.4e-7 in the final
// rates, more than the collocation's own), and constraint_tolerance is the acceptance's 1e-5 F_max:
// at the collocation points the re-simulated force exceeds 24 N by 2.6e-5 N on the file's mesh
// (the multipliers' O(h^3) discretisation error; docs/lifted-transcription.md §9).
#include <algorithm>
#include <cmath>
#include <cstdio>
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

// The largest g of the path constraint on `times` (lambda from the augmented system).
double LargestOnGrid(const LoadedProblem& lp, const Eigen::VectorXd& c,
                     const std::vector<double>& times, double* at) {
  ocp::OcpObjective objective(lp.problem, lp.spec.solver.options.integrator);
  dae::Trajectory tr;
  double cost = 0.0;
  std::string error;
  EXPECT_TRUE(objective.Simulate(c, times, &tr, &cost, nullptr, nullptr, &error)) << error;
  ocp::AugmentedSystem aug(*lp.problem.model);
  const ocp::PathConstraint& path = lp.problem.path_constraints[0];
  double worst = -INFINITY;
  for (size_t i = 0; i < tr.t.size(); ++i) {
    const Eigen::Index k = static_cast<Eigen::Index>(i);
    Eigen::VectorXd lambda;
    aug.Solve(tr.q.col(k), tr.v.col(k), tr.u.col(k), &lambda, nullptr);
    const double g = path.g(tr.t[i], tr.q.col(k), tr.v.col(k), lambda, tr.u.col(k), nullptr,
                            nullptr, nullptr, nullptr);
    if (g > worst) {
      worst = g;
      *at = tr.t[i];
    }
  }
  return worst;
}

TEST(Mp3cCollocation, AgreesWithTheReference) {
  const problems::ConstrainedReference* ref = problems::FindConstrainedReference("MP-3c");
  ASSERT_NE(ref, nullptr);
  const LoadedProblem lp = LoadProblem(std::string(DMOC_SOURCE_DIR) + "/problems/mp-3c.yaml",
                                       {"solver.transcription=collocation",
                                        "solver.constraint_tolerance=2.4e-4",
                                        "solver.integrator.rtol=1e-11",
                                        "solver.integrator.atol=1e-13"});
  ocp::SolverSummary s;
  ocp::Solution sol;
  ocp::Solve(lp.spec.solver.options, lp.problem, OutputTimes(lp), Eigen::VectorXd(), &s, &sol);
  ASSERT_TRUE(sol.ok) << sol.message;
  std::printf("MP-3c collocation: %s; %s\n", ocp::TerminationTypeName(s.termination_type),
              s.message.c_str());
  EXPECT_EQ(s.termination_type, ocp::TerminationType::kConverged);
  EXPECT_NEAR(sol.cost, ref->J, 1e-5 * ref->J);
  ASSERT_EQ(s.constraints.size(), 5u);
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(s.constraints[k].value, 0.0, 1e-7) << s.constraints[k].name;
  const double f_max = 24.0;
  EXPECT_EQ(s.constraints[4].kind, "path");
  EXPECT_EQ(s.constraints[4].grid_points, 3 * 120 + 1);
  std::vector<double> fine(2001);
  for (size_t i = 0; i < fine.size(); ++i) fine[i] = i / 2000.0;
  double worst_t = 0.0;
  const double worst = LargestOnGrid(lp, sol.coefficients, fine, &worst_t);
  EXPECT_LE(worst - f_max, 1e-5 * f_max) << "at t = " << worst_t;
  ocp::OcpObjective at_samples(lp.problem, lp.spec.solver.options.integrator);
  std::vector<double> samples(ref->t_samples, ref->t_samples + 5);
  dae::Trajectory ts;
  double cost = 0.0;
  std::string error;
  ASSERT_TRUE(at_samples.Simulate(sol.coefficients, samples, &ts, &cost, nullptr, nullptr, &error));
  for (int i = 0; i < 5; ++i) {
    if (std::abs(samples[i] - ref->arc_end) < 0.05 || samples[i] < 0.05) continue;
    for (int j = 0; j < 2; ++j)
      EXPECT_NEAR(ts.u(j, i), ref->u_samples[i][j], 1e-3 * ref->max_abs_u)
          << "u" << j + 1 << " at t = " << samples[i];
  }
  EXPECT_NEAR(s.constraints[4].multiplier, ref->path_multiplier_integral,
              2e-2 * ref->path_multiplier_integral);
  std::printf("MP-3c collocation: J %.11g (ref %.11g), IPOPT iterations %d, %.1f s, force at the "
              "collocation points %.9g, on the fine grid %.9g at t = %.4f, path multiplier sum "
              "%.6g (ref %.6g)\n",
              sol.cost, ref->J, s.num_iterations, s.total_time_seconds, s.constraints[4].value,
              worst, worst_t, s.constraints[4].multiplier, ref->path_multiplier_integral);
}

}  // namespace
}  // namespace apps
