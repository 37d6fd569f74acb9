// CH-N references (N <= 4): converged to the boundary tolerance, and J independent of the
// CVODES tolerances and of the shooting mesh. Labelled "slow" (CH-4 alone takes seconds): the
// refinements are warm-started from the base solution to keep it short.
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "problems/reference/solve_reference.h"

namespace problems {
namespace {

constexpr double kRefinementTol = 1e-9;  // relative change of J

void CheckChain(int n) {
  const std::string id = "CH-" + std::to_string(n);
  SCOPED_TRACE(id);
  const ReferenceProblem problem = ReferenceProblem::Catalogue(id);
  ReferenceOptions base_options;
  const int k = base_options.shooting.intervals;
  // Sample the base solution on the node grid of twice as many intervals (for the warm start).
  for (int i = 0; i <= 2 * k; ++i) base_options.output_times.push_back(problem.tf * i / (2 * k));
  const ReferenceSolution base = SolveReference(problem, base_options);
  ASSERT_EQ(base.status, ReferenceStatus::kConverged) << base.message;
  EXPECT_LE(base.residual, 1e-10);
  EXPECT_GT(base.J, 0.0);

  ReferenceOptions tight;
  tight.shooting.integrator.rtol /= 10.0;
  tight.shooting.integrator.atol /= 10.0;
  tight.shooting.residual_tol /= 10.0;
  tight.initial_nodes = base.nodes;
  const ReferenceSolution fine = SolveReference(problem, tight);
  ASSERT_EQ(fine.status, ReferenceStatus::kConverged) << fine.message;
  EXPECT_LT(std::abs(fine.J - base.J), kRefinementTol * base.J);

  ReferenceOptions mesh;
  mesh.shooting.intervals = 2 * k;
  mesh.initial_nodes.resize(2 * base.x.rows(), 2 * k);
  mesh.initial_nodes << base.x.leftCols(2 * k), base.p.leftCols(2 * k);
  const ReferenceSolution remeshed = SolveReference(problem, mesh);
  ASSERT_EQ(remeshed.status, ReferenceStatus::kConverged) << remeshed.message;
  EXPECT_LT(std::abs(remeshed.J - base.J), kRefinementTol * base.J);
  std::printf("%s J %.12g: tight %.1e, 2K %.1e (relative); %.3f s, %d Newton iterations\n",
              id.c_str(), base.J, std::abs(fine.J - base.J) / base.J,
              std::abs(remeshed.J - base.J) / base.J, base.wall_seconds, base.newton_iterations);
}

TEST(ReferenceSolverChain, OneToFourLinks) {
  for (int n = 1; n <= 4; ++n) CheckChain(n);
}

}  // namespace
}  // namespace problems
