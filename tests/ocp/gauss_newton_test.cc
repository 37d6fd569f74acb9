// The Gauss-Newton model of the terminal penalties (objective.h, GaussNewtonModel): its rows
// R = dr/dc, one backward solve each on the forward recording, against central differences of
// the simulated end state; its preconditioner against the dense inverse of B + R^T R; and
// L-BFGS and Newton-CG with it on CH-2, against plain L-BFGS.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include <gtest/gtest.h>

#include "testing/catalogue_problems.h"
#include "ocp/objective/gauss_newton_preconditioner.h"
#include "ocp/objective/ocp_objective.h"
#include "ocp/solve.h"
#include "tests/ocp/random_vector.h"

namespace ocp {
namespace {

dae::IntegratorOptions Tight() {
  dae::IntegratorOptions o;
  o.rtol = 1e-11;
  o.atol = 1e-13;
  return o;
}

// The weighted terminal residuals sqrt(w_i) (x_k(tf) - target_i) of a simulation at c.
Eigen::VectorXd TerminalResiduals(OcpObjective* obj, const Eigen::VectorXd& c) {
  dae::Trajectory traj;
  double cost = 0.0;
  std::string error;
  EXPECT_TRUE(obj->Simulate(c, {obj->problem().tf}, &traj, &cost, nullptr, nullptr, &error))
      << error;
  std::vector<double> r;
  for (const TerminalTerm& t : obj->cost().terminal_terms()) {
    const Eigen::MatrixXd& x = t.variable == Variable::kCoordinate ? traj.q : traj.v;
    for (size_t i = 0; i < t.indices.size(); ++i) {
      if (!(t.weights[i] > 0.0)) continue;
      const double target = t.targets.size() ? t.targets[i] : 0.0;
      r.push_back(std::sqrt(t.weights[i]) * (x(t.indices[i], x.cols() - 1) - target));
    }
  }
  return Eigen::Map<Eigen::VectorXd>(r.data(), static_cast<int>(r.size()));
}

class GaussNewtonRows : public ::testing::TestWithParam<const char*> {};

TEST_P(GaussNewtonRows, MatchCentralDifferencesOfTheEndState) {
  const Problem problem = MakeCatalogueProblem(GetParam(), ControlKind::kPiecewiseLinear, 10);
  OcpObjective obj(problem, Tight());
  const int n = obj.num_parameters();
  const Eigen::VectorXd c = 0.5 * ocp_test::RandomVector(n, 7) +
                            Eigen::VectorXd::Constant(n, 1.0);
  GaussNewtonModel model;
  std::string error;
  const EvaluationCounters before = obj.counters();
  ASSERT_TRUE(obj.GaussNewton(c, &model, &error)) << error;
  // One recorded forward solve at c, then one backward solve per row, or per terminal degree of
  // freedom where the residuals outnumber them (PD-2b: 6 residuals, 2 backward solves; MP-3b:
  // 12 and 4; the rows still match the differences below).
  EXPECT_EQ(obj.counters().forward_solves - before.forward_solves, 1);
  const long dof = 2 * (problem.model->nq() - problem.model->nlambda());
  EXPECT_EQ(obj.counters().backward_solves - before.backward_solves,
            std::min<long>(model.R.rows(), dof));
  EXPECT_TRUE((model.control_weights.array() > 0.0).all());
  const Eigen::VectorXd r0 = TerminalResiduals(&obj, c);
  ASSERT_EQ(model.R.rows(), r0.size());
  ASSERT_EQ(model.R.cols(), n);

  for (unsigned seed : {1u, 2u}) {
    const Eigen::VectorXd d = ocp_test::RandomVector(n, seed);
    // Richardson-extrapolated central differences (O(h^4)), limited by the end state's
    // integration noise over h: PD-2b 3e-4 at h = 1e-5, 6e-6 at 2e-3, 1.3e-6 at 1.6e-2.
    auto central = [&](double h) {
      return ((TerminalResiduals(&obj, c + h * d) - TerminalResiduals(&obj, c - h * d)) /
              (2.0 * h)).eval();
    };
    const double h = 1.6e-2;
    const Eigen::VectorXd fd = (4.0 * central(0.5 * h) - central(h)) / 3.0;
    const Eigen::VectorXd rd = model.R * d;
    const double err = (rd - fd).lpNorm<Eigen::Infinity>() / fd.lpNorm<Eigen::Infinity>();
    EXPECT_LT(err, 5e-6) << GetParam() << " seed " << seed;
  }
}

INSTANTIATE_TEST_SUITE_P(Catalogue, GaussNewtonRows, ::testing::Values("PD-2b", "MP-3b", "CH-4"));

TEST(GaussNewtonPreconditioner, IsTheInverseOfTheModel) {
  const Problem problem = MakeCatalogueProblem("MP-3b", ControlKind::kPiecewiseLinear, 10);
  OcpObjective obj(problem, Tight());
  const int n = obj.num_parameters();
  GaussNewtonModel model;
  std::string error;
  ASSERT_TRUE(obj.GaussNewton(Eigen::VectorXd::Zero(n), &model, &error)) << error;
  // B + R^T R densely: B = diag(w) G, G column by column from ApplyGram.
  Eigen::MatrixXd P(n, n);
  for (int k = 0; k < n; ++k)
    P.col(k) = obj.parameterization().ApplyGram(Eigen::VectorXd::Unit(n, k))
                   .cwiseProduct(model.control_weights);
  P += model.R.transpose() * model.R;
  const GaussNewtonPreconditioner pre(model, obj);
  const Eigen::VectorXd q = ocp_test::RandomVector(n, 3);
  const Eigen::VectorXd x = pre.Apply(q, Eigen::VectorXd::Ones(n));
  EXPECT_LT((P * x - q).norm() / q.norm(), 1e-10);
}

TEST(GaussNewtonObjective, NoModelWithoutTerminalPenalty) {
  // SM-1c has a terminal penalty; PD-2a has only u^2: no model, and no error.
  const Problem problem = MakeCatalogueProblem("PD-2a", ControlKind::kPiecewiseLinear, 10);
  OcpObjective obj(problem, Tight());
  GaussNewtonModel model;
  std::string error = "stale";
  EXPECT_FALSE(obj.GaussNewton(Eigen::VectorXd::Zero(obj.num_parameters()), &model, &error));
  EXPECT_TRUE(error.empty());
}

// ocp::Solve (its continuation stages included) with L-BFGS and Newton-CG from the model on
// CH-2 (4 terminal residuals, N = 20) reaches the optimum of plain L-BFGS, L-BFGS in fewer
// iterations. (Fewer solves too from CH-4 on, where the terminal residuals are many:
// docs/benchmarks.md §8.)
TEST(GaussNewtonSolvers, SameOptimum) {
  const Problem problem = MakeCatalogueProblem("CH-2", ControlKind::kPiecewiseLinear, 20);
  struct Run {
    Method method;
    int interval;
    double cost = 0.0;
    int iterations = 0;
  };
  std::vector<Run> runs = {{Method::kLbfgs, 0}, {Method::kLbfgs, 3}, {Method::kNewtonCg, 3}};
  for (Run& run : runs) {
    SolverOptions o;
    o.method = run.method;
    o.gauss_newton_interval = run.interval;
    o.gradient_tolerance = 1e-5;  // plain L-BFGS: noise floor at 6.7e-6
    o.max_iterations = 500;
    o.max_evaluations = 3000;
    o.integrator.rtol = 1e-9;
    o.integrator.atol = 1e-11;
    SolverSummary summary;
    Solution solution;
    Solve(o, problem, &summary, &solution);
    ASSERT_EQ(summary.termination_type, TerminationType::kConverged)
        << MethodName(run.method) << ": " << summary.message;
    run.cost = solution.cost;
    run.iterations = summary.num_iterations;
    std::printf("%s, model every %d: %d iterations, %ld + %ld solves, J = %.12g\n",
                MethodName(run.method), run.interval, run.iterations, summary.forward_solves,
                summary.backward_solves, run.cost);
  }
  EXPECT_NEAR(runs[1].cost, runs[0].cost, 1e-8 * runs[0].cost);
  EXPECT_NEAR(runs[2].cost, runs[0].cost, 1e-8 * runs[0].cost);
  EXPECT_LT(runs[1].iterations, runs[0].iterations);
}

}  // namespace
}  // namespace ocp
