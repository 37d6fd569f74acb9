// ThreadBudget (thread_budget.h), and the Gauss-Newton model's rows split across a borrowed
// thread (OcpObjective::GaussNewton): the same rows as on one thread, and the same solve.
#include <string>

#include <gtest/gtest.h>

#include "common/input_error.h"
#include "testing/catalogue_problems.h"
#include "ocp/objective/ocp_objective.h"
#include "ocp/solve.h"
#include "ocp/thread_budget.h"
#include "tests/ocp/random_vector.h"

namespace ocp {
namespace {

TEST(ThreadBudget, LendsAtMostItsCapacity) {
  ThreadBudget budget(2);
  EXPECT_EQ(budget.capacity(), 2);
  EXPECT_TRUE(budget.TryAcquire());
  {
    ThreadBudget::Lease lease(&budget);
    EXPECT_TRUE(lease.held());
    EXPECT_EQ(budget.free_threads(), 0);
    ThreadBudget::Lease none(&budget);
    EXPECT_FALSE(none.held());
  }
  EXPECT_EQ(budget.free_threads(), 1);
  budget.Release();
  EXPECT_EQ(budget.free_threads(), 2);
  EXPECT_FALSE(ThreadBudget::Lease(nullptr).held());
  EXPECT_THROW(ThreadBudget(0), common::InputError);
}

// With a budget the rows come in two halves on two recordings, the second on a helper
// objective: on a borrowed thread or, when none is free, after the first. The same rows either
// way, bit for bit, and those of one recording to the adjoint's rounding.
TEST(GaussNewtonThreads, RowsDoNotDependOnAFreeThread) {
  for (const char* id : {"MP-3b", "CH-4"}) {
    const Problem problem = MakeCatalogueProblem(id, ControlKind::kCubicSpline, 10);
    dae::IntegratorOptions io;
    io.rtol = 1e-8;
    io.atol = 1e-10;
    const int n = OcpObjective(problem, io).num_parameters();
    const Eigen::VectorXd c = ocp_test::RandomVector(n, 3);
    std::string error;
    GaussNewtonModel unsplit, threaded, inline_half;
    OcpObjective plain(problem, io);
    ASSERT_TRUE(plain.GaussNewton(c, &unsplit, &error)) << error;

    ThreadBudget free_thread(2);
    ASSERT_TRUE(free_thread.TryAcquire());  // the solve's own thread
    OcpObjective with_thread(problem, io);
    with_thread.set_thread_budget(&free_thread);
    ASSERT_TRUE(with_thread.GaussNewton(c, &threaded, &error)) << error;
    EXPECT_EQ(free_thread.free_threads(), 1) << "the helper's thread is returned";

    ThreadBudget busy(1);
    ASSERT_TRUE(busy.TryAcquire());
    OcpObjective without_thread(problem, io);
    without_thread.set_thread_budget(&busy);
    ASSERT_TRUE(without_thread.GaussNewton(c, &inline_half, &error)) << error;

    ASSERT_EQ(threaded.R.rows(), unsplit.R.rows());
    EXPECT_EQ((threaded.R - inline_half.R).lpNorm<Eigen::Infinity>(), 0.0) << id;
    EXPECT_LT((threaded.R - unsplit.R).lpNorm<Eigen::Infinity>(),
              1e-5 * unsplit.R.lpNorm<Eigen::Infinity>())
        << id;
    EXPECT_EQ(threaded.control_weights, unsplit.control_weights);
    // Both halves counted: two recordings, the backward solves of one.
    EXPECT_EQ(with_thread.counters().forward_solves, 2);
    EXPECT_EQ(with_thread.counters().backward_solves, plain.counters().backward_solves);
    EXPECT_EQ(without_thread.counters().forward_solves, 2);
  }
}

TEST(GaussNewtonThreads, SolveGivesTheSameResultWithOrWithoutAFreeThread) {
  const Problem problem = MakeCatalogueProblem("CH-2", ControlKind::kCubicSpline, 10);
  SolverOptions options;
  options.integrator.rtol = 1e-8;
  options.integrator.atol = 1e-10;
  options.gauss_newton_interval = 2;
  options.gradient_tolerance = 1e-6;
  SolverSummary threaded, inline_half;
  Solution a, b;
  ThreadBudget free_thread(2), busy(1);
  ASSERT_TRUE(free_thread.TryAcquire() && busy.TryAcquire());
  options.thread_budget = &free_thread;
  Solve(options, problem, {}, Eigen::VectorXd(), &threaded, &a);
  options.thread_budget = &busy;
  Solve(options, problem, {}, Eigen::VectorXd(), &inline_half, &b);
  ASSERT_EQ(threaded.termination_type, TerminationType::kConverged) << threaded.message;
  EXPECT_EQ(inline_half.termination_type, threaded.termination_type);
  EXPECT_EQ(inline_half.num_iterations, threaded.num_iterations);
  EXPECT_EQ(inline_half.final_cost, threaded.final_cost);
  EXPECT_EQ((b.coefficients - a.coefficients).lpNorm<Eigen::Infinity>(), 0.0);
  EXPECT_EQ(inline_half.forward_solves, threaded.forward_solves);
  EXPECT_EQ(inline_half.backward_solves, threaded.backward_solves);
}

}  // namespace
}  // namespace ocp
