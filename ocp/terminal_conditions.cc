#include "ocp/terminal_conditions.h"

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

void AdjointProjector::Terminal(const ForwardPoint& x, const Eigen::VectorXd& h_q,
                                const Eigen::VectorXd& h_v, AdjointProjection projection,
                                ProjectedAdjoint* out) {
  Project(x, -h_q, -h_v, projection, nullptr, out);
}

void AdjointProjector::Breakpoint(const ForwardPoint& x_left, const Eigen::VectorXd& a_plus,
                                  AdjointProjection projection, ProjectedAdjoint* out) {
  const int nq = dae_->nq();
  const Eigen::VectorXd b_q = a_plus.segment(0, nq);
  const Eigen::VectorXd b_v = dae_->model().mass_diagonal().cwiseProduct(a_plus.segment(nq, nq));
  const Eigen::VectorXd a_lambda = a_plus.segment(2 * nq, dae_->nlambda());
  Project(x_left, b_q, b_v, projection, &a_lambda, out);
}

void AdjointProjector::Project(const ForwardPoint& x, const Eigen::VectorXd& b_q,
                               const Eigen::VectorXd& b_v, AdjointProjection projection,
                               const Eigen::VectorXd* a_lambda_guess, ProjectedAdjoint* out) {
  AdjointDae& dae = *dae_;
  const int nq = dae.nq(), nl = dae.nlambda();
  const Eigen::VectorXd minv = dae.model().mass_diagonal().cwiseInverse();
  const Eigen::VectorXd ones = Eigen::VectorXd::Ones(nq);

  Eigen::VectorXd wld = Eigen::VectorXd::Zero(nl);  // d/dt g_lambda^T = W lambda'
  if (nl > 0 && dae.cost().depends_on_lambda()) wld = dae.LambdaGradientRate(LambdaRate(x));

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
  } else if (a_lambda_guess) {
    a_lambda = *a_lambda_guess;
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
