#include "ocp/adjoint/adjoint_projector.h"

#include <Eigen/SparseCholesky>

namespace ocp {

namespace {

using dae::SparseMatrix;

// Factorization of G D G^T (D diagonal positive): the Schur complements of the saddle systems.
struct SchurSolver {
  Eigen::SimplicialLDLT<SparseMatrix> ldlt;
  bool ok = false;
  SchurSolver(const SparseMatrix& g, const Eigen::VectorXd& d) {
    SparseMatrix s = g * d.asDiagonal() * SparseMatrix(g.transpose());
    ldlt.compute(s);
    ok = ldlt.info() == Eigen::Success;
  }
  Eigen::VectorXd Solve(const Eigen::VectorXd& b) const {
    if (b.size() == 0) return b;
    return ldlt.solve(b);
  }
};

}  // namespace

AdjointProjector::AdjointProjector(AdjointDae* dae) : dae_(dae) {}

Eigen::VectorXd AdjointProjector::LambdaRate(const ForwardPoint& x) {
  return dae_->augmented().LambdaRate(x.q, x.v, x.u, x.u_dot, time_step);
}

Eigen::VectorXd AdjointProjector::GradientRate(const ForwardPoint& x) {
  const CostFunctional& cost = dae_->cost();
  const Eigen::VectorXd lambda_dot = LambdaRate(x);
  if (cost.general_terms().empty()) return cost.LambdaGradientRate(lambda_dot);
  Eigen::VectorXd lambda, accel;
  dae_->augmented().Solve(x.q, x.v, x.u, &lambda, &accel);
  return cost.LambdaGradientRate(x.q, x.v, lambda, x.u, accel, lambda_dot, x.u_dot, time_step);
}

void AdjointProjector::Terminal(const ForwardPoint& x, const Eigen::VectorXd& h_q,
                                const Eigen::VectorXd& h_v, AdjointProjection projection,
                                ProjectedAdjoint* out) {
  Project(x, -h_q, -h_v, projection, out);
}

void AdjointProjector::Breakpoint(const ForwardPoint& x_left, const Eigen::VectorXd& a_plus,
                                  AdjointProjection projection, ProjectedAdjoint* out) {
  const int nq = dae_->nq();
  const Eigen::VectorXd b_q = a_plus.segment(0, nq);
  const Eigen::VectorXd b_v = dae_->model().mass_diagonal().cwiseProduct(a_plus.segment(nq, nq));
  Project(x_left, b_q, b_v, projection, out);
}

Eigen::VectorXd AdjointProjector::VelocityLevelResidual(const ForwardPoint& x,
                                                        const Eigen::VectorXd& a_q,
                                                        const Eigen::VectorXd& a_v) {
  AdjointDae& dae = *dae_;
  const Eigen::VectorXd minv = dae.model().mass_diagonal().cwiseInverse();
  Eigen::VectorXd wld = Eigen::VectorXd::Zero(dae.nlambda());
  if (dae.cost().depends_on_lambda()) wld = GradientRate(x);
  dae.SetForwardPoint(x.q, x.v, dae.ForwardLambda(x.q, x.v, x.lambda, x.u), nullptr, x.u);
  const auto& b = dae.blocks();
  return b.phi_q_v_q * a_v +
         b.phi_q * minv.cwiseProduct(-a_q - b.f_v.transpose() * a_v + dae.g_v()) - wld;
}

// Index 3: a_lambda from the acceleration-level adjoint constraint d/dt psi = 0, psi the
// velocity-level residual above. psi depends on a_q through -G M^-1 a_q and a_q' = K^T a_v +
// G^T a_lambda + g_q^T, so d/dt psi = D0 - G M^-1 G^T a_lambda with D0 = d/dt psi at
// a_lambda = 0: a central difference along first-order paths of the forward state and the
// adjoint (their second-order terms cancel in the difference), O(s^2).
Eigen::VectorXd AdjointProjector::IndexThreeMultiplierAdjoint(const ForwardPoint& x,
                                                              const Eigen::VectorXd& a_q,
                                                              const Eigen::VectorXd& a_v) {
  AdjointDae& dae = *dae_;
  const int nl = dae.nlambda();
  if (nl == 0) return Eigen::VectorXd();
  const Eigen::VectorXd minv = dae.model().mass_diagonal().cwiseInverse();
  Eigen::VectorXd lambda, accel;
  dae.augmented().Solve(x.q, x.v, x.u, &lambda, &accel);
  dae.SetForwardPoint(x.q, x.v, dae.ForwardLambda(x.q, x.v, x.lambda, x.u), nullptr, x.u);
  const auto& b = dae.blocks();
  const Eigen::VectorXd a_q_dot = b.K.transpose() * a_v + dae.g_q();  // at a_lambda = 0
  const Eigen::VectorXd a_v_dot = minv.cwiseProduct(-a_q - b.f_v.transpose() * a_v + dae.g_v());
  const SparseMatrix g = b.phi_q;
  const double s = acceleration_step;
  const Eigen::VectorXd ud = x.u_dot.size() ? x.u_dot : Eigen::VectorXd::Zero(x.u.size());
  Eigen::VectorXd psi[2];
  for (int i = 0; i < 2; ++i) {
    const double d = i == 0 ? s : -s;
    ForwardPoint xs = x;
    xs.t = x.t + d;
    xs.q = x.q + d * x.v;
    xs.v = x.v + d * accel;
    xs.u = x.u + d * ud;
    xs.lambda = lambda;  // unused with recompute_lambda
    psi[i] = VelocityLevelResidual(xs, a_q + d * a_q_dot, a_v + d * a_v_dot);
  }
  const Eigen::VectorXd d0 = (psi[0] - psi[1]) / (2.0 * s);
  const SchurSolver s_m(g, minv);
  return s_m.Solve(d0);
}

void AdjointProjector::Project(const ForwardPoint& x, const Eigen::VectorXd& b_q,
                               const Eigen::VectorXd& b_v, AdjointProjection projection,
                               ProjectedAdjoint* out) {
  AdjointDae& dae = *dae_;
  const int nq = dae.nq(), nl = dae.nlambda();
  const Eigen::VectorXd minv = dae.model().mass_diagonal().cwiseInverse();
  const Eigen::VectorXd ones = Eigen::VectorXd::Ones(nq);

  Eigen::VectorXd wld = Eigen::VectorXd::Zero(nl);  // d/dt g_lambda^T (= W lambda' for squares)
  if (nl > 0 && dae.cost().depends_on_lambda()) wld = GradientRate(x);

  // The same multipliers as the backward residual will see at this point.
  dae.SetForwardPoint(x.q, x.v, dae.ForwardLambda(x.q, x.v, x.lambda, x.u), nullptr, x.u);
  const auto& b = dae.blocks();
  const SparseMatrix& G = b.phi_q;
  const SparseMatrix& Gv = b.phi_q_v_q;
  const SchurSolver s_m(G, minv);   // G M^-1 G^T
  const SchurSolver s_i(G, ones);   // G G^T

  Eigen::VectorXd a_v, a_q;
  out->nu1 = Eigen::VectorXd::Zero(nl);
  out->nu2 = Eigen::VectorXd::Zero(nl);
  if (projection != AdjointProjection::kNone) {
    const bool euclid = projection == AdjointProjection::kEuclidean;
    Eigen::VectorXd aq0;
    if (euclid) {
      a_v = minv.cwiseProduct(b_v);
      a_v += G.transpose() * s_i.Solve(dae.g_lambda() - G * a_v);
      aq0 = b_q;
    } else {
      out->nu1 = s_m.Solve(dae.g_lambda() - G * minv.cwiseProduct(b_v));
      a_v = minv.cwiseProduct(b_v + G.transpose() * out->nu1);
      aq0 = b_q + Gv.transpose() * out->nu1;
    }
    if (dae.ggl()) {
      out->nu2 = s_i.Solve(-(G * aq0));
    } else {
      out->nu2 = s_m.Solve(G * minv.cwiseProduct(-aq0 - b.f_v.transpose() * a_v + dae.g_v()) +
                           Gv * a_v - wld);
    }
    a_q = aq0 + G.transpose() * out->nu2;
  } else {
    a_v = minv.cwiseProduct(b_v);
    a_q = b_q;
  }

  out->a = Eigen::VectorXd::Zero(dae.size());
  out->a_dot = Eigen::VectorXd::Zero(dae.size());
  out->a.segment(0, nq) = a_q;
  out->a.segment(nq, nq) = a_v;
  Eigen::VectorXd a_mu = Eigen::VectorXd::Zero(nl), a_lambda = Eigen::VectorXd::Zero(nl);
  const Eigen::VectorXd fvT_av = b.f_v.transpose() * a_v;
  if (dae.ggl()) {
    a_mu = s_m.Solve(wld - Gv * a_v - G * minv.cwiseProduct(-a_q - fvT_av + dae.g_v()));
    a_lambda = s_i.Solve(-(Gv * a_q) -
                         G * (b.K.transpose() * a_v + Gv.transpose() * a_mu + dae.g_q()));
    out->a.segment(2 * nq + nl, nl) = a_mu;
  } else {
    a_lambda = IndexThreeMultiplierAdjoint(x, a_q, a_v);
    // IndexThreeMultiplierAdjoint moved the AdjointDae's point: back to x.
    dae.SetForwardPoint(x.q, x.v, dae.ForwardLambda(x.q, x.v, x.lambda, x.u), nullptr, x.u);
  }
  out->a.segment(2 * nq, nl) = a_lambda;
  const Eigen::VectorXd a_v_dot =
      minv.cwiseProduct(-a_q - fvT_av + G.transpose() * a_mu + dae.g_v());
  const Eigen::VectorXd a_q_dot =
      b.K.transpose() * a_v + G.transpose() * a_lambda + Gv.transpose() * a_mu + dae.g_q();
  out->a_dot.segment(0, nq) = a_q_dot;
  out->a_dot.segment(nq, nq) = a_v_dot;

  out->position_residual = nl ? (G * a_v - dae.g_lambda()).cwiseAbs().maxCoeff() : 0.0;
  if (dae.ggl())
    out->velocity_residual = nl ? (G * a_q).cwiseAbs().maxCoeff() : 0.0;
  else
    out->velocity_residual = nl ? (Gv * a_v + G * a_v_dot - wld).cwiseAbs().maxCoeff() : 0.0;
}

}  // namespace ocp
