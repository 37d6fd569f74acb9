// Mesh refinement of the lifted transcription (ocp/collocation/mesh_refinement.h): the defect
// between the stages is the collocation residual at the stages themselves (so the estimate
// interpolates what the NLP imposes), the marking rule, and PD-2b from a coarse mesh refined
// until the NLP's J and the re-simulated J agree to the requested tolerance, which the coarse
// mesh alone does not meet, with the re-simulated J then within 1e-6 of J*.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "dae/forward_integrator.h"
#include "ocp/collocation/collocation_nlp.h"
#include "ocp/collocation/mesh_refinement.h"
#include "ocp/collocation/radau_iia.h"
#include "ocp/solve.h"
#include "testing/catalogue_problems.h"

namespace ocp {
namespace collocation {
namespace {

TEST(CollocationDefect, IsTheStageResidualAtTheStages) {
  const Problem problem = MakeCatalogueProblem("MP-3b", ControlKind::kCubicSpline, 6);
  dae::ForwardIntegrator forward(*problem.model, dae::IntegratorOptions());
  const ControlParameterization p = problem.MakeParameterization();
  const dae::ConsistentState x0 = forward.MakeConsistent(
      problem.t0, problem.InitialPositions(), problem.InitialVelocities(),
      ParameterizedControl(p, problem.InitialCoefficients()), problem.held_q, problem.held_v,
      problem.max_initial_correction);
  CollocationNlp nlp(problem, CollocationMesh::Uniform(p, 2), x0);
  std::mt19937 rng(7);
  std::uniform_real_distribution<> d(-0.3, 0.3);
  Eigen::VectorXd x(nlp.num_variables());
  for (int k = 0; k < x.size(); ++k) x[k] = d(rng);
  Eigen::VectorXd g;
  nlp.Constraints(x, &g);
  const int nq = problem.model->nq();
  for (int i = 0; i < nlp.mesh().size(); ++i)
    for (int j = 0; j < 3; ++j) {
      const Eigen::VectorXd defect = nlp.Defect(x, i, Radau().c[j]);
      const Eigen::VectorXd rows = g.segment(nlp.row_index(3 * i + j), 2 * nq);
      EXPECT_LT((defect - rows).cwiseAbs().maxCoeff(), 1e-10 * (1.0 + rows.cwiseAbs().maxCoeff()))
          << "interval " << i << " stage " << j;
    }
}

TEST(MeshRefinement, DoublesTheIntervalsAboveTheEquidistributedShare) {
  const Problem problem = MakeCatalogueProblem("PD-2b", ControlKind::kCubicSpline, 4);
  const ControlParameterization p = problem.MakeParameterization();
  const CollocationMesh mesh(p, {1, 2, 1, 1});
  // Control interval shares 0.5, 0.05 + 0.05, 0.01, 0.3 against the target 1.0 / 4.
  const std::vector<double> eta = {0.5, 0.05, 0.05, 0.01, 0.3};
  EXPECT_EQ(RefinedSubintervals(mesh, eta, 1.0, 64), (std::vector<int>{2, 2, 1, 2}));
  EXPECT_EQ(RefinedSubintervals(mesh, eta, 1.0, 2), (std::vector<int>{2, 2, 1, 2}));
  // None above the share: those with at least half the largest share.
  EXPECT_EQ(RefinedSubintervals(mesh, eta, 100.0, 64), (std::vector<int>{2, 2, 1, 2}));
  const std::vector<double> small = {0.1, 0.01, 0.01, 0.01, 0.06};
  EXPECT_EQ(RefinedSubintervals(mesh, small, 100.0, 64), (std::vector<int>{2, 2, 1, 2}));
  const std::vector<double> one = {0.1, 0.01, 0.01, 0.01, 0.01};
  EXPECT_EQ(RefinedSubintervals(mesh, one, 100.0, 64), (std::vector<int>{2, 2, 1, 1}));
  // At the cap nothing grows.
  const CollocationMesh full(p, {2, 2, 2, 2});
  EXPECT_EQ(RefinedSubintervals(full, {1, 1, 1, 1, 1, 1, 1, 1}, 1.0, 2), full.subintervals());
}

TEST(MeshRefinement, RefinesPd2bUntilTheCostToleranceHolds) {
  constexpr double kTolerance = 1e-7;
  const Problem problem = MakeCatalogueProblem("PD-2b", ControlKind::kCubicSpline, 5);
  SolverOptions options;
  options.transcription = Transcription::kCollocation;
  options.collocation.refinement_tolerance = kTolerance;
  SolverSummary summary;
  Solution solution;
  Solve(options, problem, &summary, &solution);
  ASSERT_TRUE(solution.ok) << solution.message;
  ASSERT_EQ(summary.termination_type, TerminationType::kConverged) << summary.message;
  const CollocationReport& r = summary.collocation;
  ASSERT_GE(r.passes.size(), 2u);
  for (const MeshPass& pass : r.passes)
    std::printf("%d intervals: %d iterations, J (NLP) %.10f, J (IDAS) %.10f, estimate %.2e\n",
                pass.intervals, pass.iterations, pass.nlp_cost, pass.resimulated_cost,
                pass.estimated_error);
  auto relative = [](const MeshPass& pass) {
    return std::abs(pass.nlp_cost - pass.resimulated_cost) /
           std::max(1.0, std::abs(pass.resimulated_cost));
  };
  // The coarse mesh alone misses the tolerance; the last one meets it, and the loop says so.
  EXPECT_GT(relative(r.passes.front()), kTolerance);
  EXPECT_LE(relative(r.passes.back()), kTolerance);
  EXPECT_TRUE(r.refinement_met);
  EXPECT_GT(r.passes.back().intervals, r.passes.front().intervals);
  for (size_t k = 1; k < r.passes.size(); ++k)
    EXPECT_LT(r.passes[k].estimated_error, r.passes[k - 1].estimated_error);
  // The solve's J is the re-simulated one of the last pass's control, within 1e-6 of J*.
  EXPECT_NEAR(solution.cost, r.passes.back().resimulated_cost, 1e-9 * std::abs(solution.cost));
  const double j_star = CatalogueReferenceCost("PD-2b");
  EXPECT_LT(std::abs(solution.cost - j_star) / j_star, 1e-6);
}

}  // namespace
}  // namespace collocation
}  // namespace ocp
