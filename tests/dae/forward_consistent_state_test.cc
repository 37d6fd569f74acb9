// Consistent initial values (dae/consistent_state.h): the projection is the M-weighted nearest
// point of the constraint manifold (first-order condition M (q - q0) = -Phi_q^T nu), the
// velocities satisfy Phi_q v = 0 with the same minimality, and a, lambda solve the augmented
// system (Suh eq. 4.15) including the curvature term (Phi_q v)_q v.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

#include "dae/catalogue_models.h"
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

}  // namespace
}  // namespace dae
