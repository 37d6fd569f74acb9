// Consistent initial values (dae/consistent_state.h): the projection is the M-weighted nearest
// point of the constraint manifold (first-order condition M (q - q0) = -Phi_q^T nu), the
// velocities satisfy Phi_q v = 0 with the same minimality, and a, lambda solve the augmented
// system (Suh eq. 4.15) including the curvature term (Phi_q v)_q v.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

#include "dae/augmented_solver.h"
#include "testing/catalogue_models.h"
#include "dae/consistent_state.h"
#include "dae/forward_integrator.h"

namespace dae {
namespace {

// Residual of "x lies in the range of Phi_q^T", relative to |x|.
double OutOfRange(const Eigen::MatrixXd& g, const Eigen::VectorXd& x) {
  const Eigen::VectorXd nu = g.transpose().colPivHouseholderQr().solve(x);
  return (g.transpose() * nu - x).norm() / std::max(1e-300, x.norm());
}

void CheckProjection(const DescriptorModel& model, double perturbation) {
  const int nq = model.nq(), nl = model.nlambda();
  Eigen::VectorXd q0 = model.InitialPositions(), v0 = model.InitialVelocities();
  for (int i = 0; i < nq; ++i) {
    q0[i] += perturbation * std::sin(1.0 + 3.0 * i);
    v0[i] += perturbation * std::cos(2.0 + 5.0 * i);
  }
  const Eigen::VectorXd u = Eigen::VectorXd::LinSpaced(model.nu(), 0.5, 1.5);
  ConsistencyOptions options;
  options.max_correction = 0.1;
  const ConsistentState s = ProjectToConsistentState(model, 0.0, q0, v0, u, {}, {}, options);

  ModelData data = model.CreateData();
  model.CalcDerivatives(s.q, s.v, s.lambda, u, &data);
  const Eigen::MatrixXd g(data.phi_q);
  const Eigen::VectorXd m = model.mass_diagonal();
  EXPECT_LT(data.phi.lpNorm<Eigen::Infinity>(), 1e-13);
  EXPECT_LT((g * s.v).lpNorm<Eigen::Infinity>(), 1e-13);
  // Minimal M-weighted changes.
  EXPECT_LT(OutOfRange(g, m.cwiseProduct(s.q - q0)), 1e-9);
  EXPECT_LT(OutOfRange(g, m.cwiseProduct(s.v - v0)), 1e-9);
  // Augmented system.
  const Eigen::VectorXd dyn = m.cwiseProduct(s.a) - g.transpose() * s.lambda - data.f;
  const Eigen::VectorXd acc = g * s.a + data.phi_q_v_q * s.v;
  EXPECT_LT(dyn.lpNorm<Eigen::Infinity>(), 1e-11 * std::max(1.0, data.f.lpNorm<Eigen::Infinity>()));
  EXPECT_LT(acc.lpNorm<Eigen::Infinity>(), 1e-11);
  EXPECT_EQ(s.lambda.size(), nl);
}

TEST(ConsistentState, PendulumProjection) {
  CheckProjection(MakePendulum(10, 1, -0.5236, 1), 1e-3);
}
TEST(ConsistentState, ArmProjection) {
  CheckProjection(MakeTwoLinkArm(1, 0.5, 1, 0.5, -M_PI / 3, -M_PI / 6), 1e-3);
}
TEST(ConsistentState, SlidingMassesProjection) {
  CheckProjection(MakeSlidingMasses(10, 20, 5, 10, 1, 2), 1e-3);
}
TEST(ConsistentState, ChainProjection) { CheckProjection(MakeChain(8), 5e-3); }

// At a breakpoint the integrator re-projects with the new control: a and lambda change, q and v
// do not (they are already consistent).
TEST(ConsistentState, NewControlChangesOnlyAccelerationAndMultipliers) {
  const DescriptorModel model = MakeTwoLinkArm(1, 0.5, 1, 0.5, -M_PI / 3, -M_PI / 6);
  ConsistencyOptions options;
  const ConsistentState a =
      ProjectToConsistentState(model, 0.3, model.InitialPositions(), model.InitialVelocities(),
                               Eigen::Vector2d(0, 0), {}, {}, options);
  const ConsistentState b =
      ProjectToConsistentState(model, 0.3, a.q, a.v, Eigen::Vector2d(2, -1), {}, {}, options);
  EXPECT_EQ(b.t, 0.3);
  EXPECT_LT((a.q - b.q).lpNorm<Eigen::Infinity>(), 1e-15);
  EXPECT_LT((a.v - b.v).lpNorm<Eigen::Infinity>(), 1e-15);
  EXPECT_GT((a.a - b.a).norm(), 0.1);
  EXPECT_GT((a.lambda - b.lambda).norm(), 0.1);
}

// The prepared augmented solver (dae/augmented_solver.h, used at restarts and for rates) gives
// the same multipliers and accelerations as the from-scratch solve, and its projection of a
// slightly perturbed state lands on the manifold with the same velocities as the full one.
TEST(AugmentedSolver, MatchesTheFromScratchSolveAndProjection) {
  for (const DescriptorModel& model :
       {MakePendulum(10.0, 1.0, -0.5236, 1.0), MakeTwoLinkArm(1, 0.5, 1, 0.5, -1.0, -0.5),
        MakeSlidingMasses(10.0, 20.0, 5.0, 10.0, 1.0, 2.0), MakeChain(16)}) {
    const int nq = model.nq();
    const Eigen::VectorXd u = Eigen::VectorXd::LinSpaced(model.nu(), 0.5, 1.5);
    Eigen::VectorXd q = model.InitialPositions(), v = model.InitialVelocities();
    for (int i = 0; i < nq; ++i) {
      q[i] += 1e-7 * std::sin(1.0 + 3.0 * i);
      v[i] += 0.3 * std::cos(2.0 + 5.0 * i);
    }
    AugmentedSolver solver(model);
    ModelData data = model.CreateData();
    Eigen::VectorXd a_ref, l_ref, a, l;
    SolveAugmentedSystem(model, q, v, u, &data, &a_ref, &l_ref);
    ASSERT_TRUE(solver.Solve(q, v, u, &l, &a));
    const double lscale = std::max(1.0, l_ref.lpNorm<Eigen::Infinity>());
    EXPECT_LT((l - l_ref).lpNorm<Eigen::Infinity>(), 1e-12 * lscale);
    EXPECT_LT((a - a_ref).lpNorm<Eigen::Infinity>(), 1e-12 * std::max(1.0, a_ref.norm()));

    ConsistencyOptions co;
    co.max_correction = 10.0;
    const ConsistentState ref = ProjectToConsistentState(model, 0.0, q, v, u, {}, {}, co);
    Eigen::VectorXd pq = q, pv = v;
    ASSERT_TRUE(solver.Project(1e-13, 20, u, &pq, &pv, &l, &a));
    model.CalcDerivatives(pq, pv, l, u, &data);
    EXPECT_LT(data.phi.lpNorm<Eigen::Infinity>(), 1e-13);
    EXPECT_LT((data.phi_q * pv).lpNorm<Eigen::Infinity>(), 1e-12);
    // Gauss-Newton from a point 1e-7 off: the same point to second order.
    EXPECT_LT((pq - ref.q).lpNorm<Eigen::Infinity>(), 1e-12);
    EXPECT_LT((pv - ref.v).lpNorm<Eigen::Infinity>(), 1e-10);
    EXPECT_LT((l - ref.lambda).lpNorm<Eigen::Infinity>(), 1e-9 * lscale);
  }
}

}  // namespace
}  // namespace dae
