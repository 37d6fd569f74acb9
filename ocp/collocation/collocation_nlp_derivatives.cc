// CollocationNlp's exact sparse derivatives: the Jacobian of the stage residuals and the
// Hessian of the Lagrangian, emitted block by block (docs/lifted-transcription.md §2.3).
#include <algorithm>
#include <cmath>

#include <Eigen/SparseCore>

#include "ocp/collocation/collocation_nlp.h"
#include "ocp/collocation/collocation_nlp_internal.h"
#include "ocp/collocation/radau_iia.h"

namespace ocp {
namespace collocation {

namespace {

Eigen::VectorXd Gather(const Eigen::VectorXd& x, int offset, const std::vector<int>& idx) {
  Eigen::VectorXd out(idx.size());
  for (size_t a = 0; a < idx.size(); ++a) out[a] = x[offset + idx[a]];
  return out;
}

}  // namespace

void CollocationNlp::EmitJacobian(const Eigen::VectorXd& x) {
  Stage stage;
  const double ratio = Step(x, 0) / mesh_.interval(0).h;
  for (int s = 0; s < num_points(); ++s) {
    Evaluate(x, s, &stage);
    EmitStageJacobian(s, stage, ratio);
    if (free_tf_.free) EmitTimeJacobian(x, s);
  }
  EmitTerminalJacobian(x);
  EmitFunctionalJacobian(x);
}

void CollocationNlp::EmitTimeJacobian(const Eigen::VectorXd& x, int point) {
  Eigen::VectorXd dq, dv;
  StageRates(x, point, &dq, &dv);
  const double horizon = FinalTime(x) - problem_.t0;
  const Eigen::VectorXd& mass = model_.mass_diagonal();
  const int r = row_index(point);
  for (int n = 0; n < nq_; ++n) {
    jacobian_.Add(r + n, tf_index(), -dq[n] / horizon);
    jacobian_.Add(r + nq_ + n, tf_index(), -mass[n] * dv[n] / horizon);
  }
}

void CollocationNlp::EmitTerminalJacobian(const Eigen::VectorXd& x) {
  const int last = num_points() - 1;
  Eigen::VectorXd gq, gv;
  for (int k = 0; k < nt_; ++k) {
    problem_.terminal_constraints[k].g(x.segment(q_index(last), nq_),
                                       x.segment(v_index(last), nq_), &gq, &gv);
    for (int n = 0; n < nq_; ++n) {
      jacobian_.Add(terminal_row(k), q_index(last) + n, gq[n]);
      jacobian_.Add(terminal_row(k), v_index(last) + n, gv[n]);
    }
  }
}

// Rows of stage point s (interval i, stage j) against: the interval's four points (the
// differentiation matrix), the stage's own (q, v, lambda, mu), and the control coefficients.
void CollocationNlp::EmitStageJacobian(int point, const Stage& stage, double ratio) {
  TripletAssembler& a = jacobian_;
  const int i = point / 3, j = point % 3;
  const double h = mesh_.interval(i).h * ratio;
  const Eigen::VectorXd& mass = model_.mass_diagonal();
  const int r = row_index(point), rq = r, rv = r + nq_, rp = r + 2 * nq_, rw = rp + nl_;
  const int cq = q_index(point), cv = v_index(point);
  for (int k = 0; k < 4; ++k) {
    if (k == 0 && i == 0) continue;  // the initial state is data
    const int p = k == 0 ? 3 * i - 1 : 3 * i + k - 1;
    const double coef = Radau().D(j, k) / h;
    for (int n = 0; n < nq_; ++n) {
      a.Add(rq + n, q_index(p) + n, coef);
      a.Add(rv + n, v_index(p) + n, coef * mass[n]);
    }
  }
  for (int n = 0; n < nq_; ++n) a.Add(rq + n, cv + n, -1.0);
  for (size_t e = 0; e < elements_->constraints.size(); ++e) {
    const auto& map = elements_->constraints[e];
    const dae::ConstraintData& d = stage.constraint[e];
    const int nloc = static_cast<int>(map.coords.size());
    Eigen::MatrixXd h_mu = Eigen::MatrixXd::Zero(nloc, nloc), h_lam = h_mu;
    for (int m = 0; m < map.size; ++m) {
      h_mu += stage.mu[map.offset + m] * d.hess[m];
      h_lam += stage.lambda[map.offset + m] * d.hess[m];
    }
    for (int b = 0; b < nloc; ++b)
      for (int c = 0; c < nloc; ++c) {
        a.Add(rq + map.coords[b], cq + map.coords[c], h_mu(b, c));
        a.Add(rv + map.coords[b], cq + map.coords[c], -h_lam(b, c));
      }
    for (int m = 0; m < map.size; ++m) {
      const Eigen::VectorXd hv = d.hess[m] * stage.cv[e];  // row m of (Phi_q v)_q
      for (int b = 0; b < nloc; ++b) {
        a.Add(rq + map.coords[b], mu_index(point) + map.offset + m, d.jac(m, b));
        a.Add(rv + map.coords[b], lambda_index(point) + map.offset + m, -d.jac(m, b));
        a.Add(rp + map.offset + m, cq + map.coords[b], d.jac(m, b));
        a.Add(rw + map.offset + m, cq + map.coords[b], hv[b]);
        a.Add(rw + map.offset + m, cv + map.coords[b], d.jac(m, b));
      }
    }
  }
  for (size_t e = 0; e < elements_->forces.size(); ++e) {
    const std::vector<int>& coords = elements_->forces[e];
    const dae::ForceData& d = stage.force[e];
    for (size_t b = 0; b < coords.size(); ++b)
      for (size_t c = 0; c < coords.size(); ++c) {
        a.Add(rv + coords[b], cq + coords[c], -d.d_dq(b, c));
        a.Add(rv + coords[b], cv + coords[c], -d.d_dv(b, c));
      }
  }
  const dae::SparseMatrix& input = model_.input_matrix();
  for (int in = 0; in < nu_; ++in)
    for (dae::SparseMatrix::InnerIterator it(input, in); it; ++it)
      for (int b = 0; b < control_.num_active(); ++b)
        a.Add(rv + it.row(), control_index() + control_.index(first_basis_[point] + b, in),
              -it.value() * basis_[point][b]);
}

void CollocationNlp::EmitHessian(const Eigen::VectorXd& x, double sigma,
                                 const Eigen::VectorXd& y) {
  Stage stage;
  const double ratio = Step(x, 0) / mesh_.interval(0).h;
  for (int s = 0; s < num_points(); ++s) {
    Evaluate(x, s, &stage);
    EmitStageHessian(s, stage, sigma, y, ratio);
    if (free_tf_.free) EmitTimeHessian(x, s, sigma, y);
  }
  EmitTerminalHessian(x, y);
  EmitFunctionalHessian(x, y);
  // The terminal cost at the last node.
  const int last = num_points() - 1;
  for (const TerminalTerm& t : cost_.terminal_terms()) {
    const int base = t.variable == Variable::kCoordinate ? q_index(last) : v_index(last);
    for (size_t k = 0; k < t.indices.size(); ++k)
      hessian_.AddSymmetric(base + t.indices[k], base + t.indices[k], sigma * t.weights[k]);
  }
}

// The stage's part of sigma J + y^T R: the curvature of Phi_q^T mu, Phi_q^T lambda, Phi and
// Phi_q v (elements' Hessians and third derivatives), of the forces, and of the running cost.
void CollocationNlp::EmitStageHessian(int point, const Stage& stage, double sigma,
                                      const Eigen::VectorXd& y, double ratio) {
  TripletAssembler& a = hessian_;
  const int r = row_index(point);
  const int cq = q_index(point), cv = v_index(point);
  for (size_t e = 0; e < elements_->constraints.size(); ++e) {
    const auto& map = elements_->constraints[e];
    const dae::Constraint& element = model_.constraint(static_cast<int>(e));
    const dae::ConstraintData& d = stage.constraint[e];
    const int nloc = static_cast<int>(map.coords.size());
    const Eigen::VectorXd yq = Gather(y, r, map.coords), yv = Gather(y, r + nq_, map.coords);
    const Eigen::VectorXd yp = y.segment(r + 2 * nq_ + map.offset, map.size);
    const Eigen::VectorXd yw = y.segment(r + 2 * nq_ + nl_ + map.offset, map.size);
    const Eigen::VectorXd mu = stage.mu.segment(map.offset, map.size);
    const Eigen::VectorXd lam = stage.lambda.segment(map.offset, map.size);
    Eigen::MatrixXd hqq = Eigen::MatrixXd::Zero(nloc, nloc), hqv = hqq;
    element.AddThirdOrder(stage.cq[e], mu, yq, &hqq);
    element.AddThirdOrder(stage.cq[e], -lam, yv, &hqq);
    element.AddThirdOrder(stage.cq[e], yw, stage.cv[e], &hqq);
    for (int m = 0; m < map.size; ++m) {
      hqq += yp[m] * d.hess[m];
      hqv += yw[m] * d.hess[m];
    }
    for (int b = 0; b < nloc; ++b)
      for (int c = 0; c < nloc; ++c) {
        a.AddSymmetric(cq + map.coords[b], cq + map.coords[c], hqq(b, c));
        a.Add(cq + map.coords[b], cv + map.coords[c], hqv(b, c));
      }
    for (int m = 0; m < map.size; ++m) {
      const Eigen::VectorXd hyq = d.hess[m] * yq, hyv = d.hess[m] * yv;
      for (int b = 0; b < nloc; ++b) {
        a.Add(mu_index(point) + map.offset + m, cq + map.coords[b], hyq[b]);
        a.Add(lambda_index(point) + map.offset + m, cq + map.coords[b], -hyv[b]);
      }
    }
  }
  for (size_t e = 0; e < elements_->forces.size(); ++e) {
    const std::vector<int>& coords = elements_->forces[e];
    const int nloc = static_cast<int>(coords.size());
    Eigen::MatrixXd hqq = Eigen::MatrixXd::Zero(nloc, nloc), hqv = hqq, hvv = hqq;
    model_.force_element(static_cast<int>(e))
        .AddSecondOrder(stage.fq[e], stage.fv[e], -Gather(y, r + nq_, coords), &hqq, &hqv, &hvv);
    for (int b = 0; b < nloc; ++b)
      for (int c = 0; c < nloc; ++c) {
        a.AddSymmetric(cq + coords[b], cq + coords[c], hqq(b, c));
        a.Add(cq + coords[b], cv + coords[c], hqv(b, c));
        a.AddSymmetric(cv + coords[b], cv + coords[c], hvv(b, c));
      }
  }
  EmitCostHessian(point, sigma * mesh_.interval(point / 3).h * ratio * Radau().b[point % 3]);
}

// The free tf's row of the Hessian at a stage: y^T (R_q, R_v) depends on tf through the rates
// (1 / (tf - t0)) (1/h_0) sum_k D_jk x_k, the running cost's quadrature weight linearly.
void CollocationNlp::EmitTimeHessian(const Eigen::VectorXd& x, int point, double sigma,
                                     const Eigen::VectorXd& y) {
  TripletAssembler& a = hessian_;
  const int i = point / 3, j = point % 3, r = row_index(point), t = tf_index();
  const double horizon = FinalTime(x) - problem_.t0, h = Step(x, i);
  const Eigen::VectorXd& mass = model_.mass_diagonal();
  const Eigen::VectorXd yq = y.segment(r, nq_), yv = y.segment(r + nq_, nq_);
  Eigen::VectorXd dq, dv;
  StageRates(x, point, &dq, &dv);
  a.AddSymmetric(t, t, 2.0 * (yq.dot(dq) + yv.dot(mass.cwiseProduct(dv))) / (horizon * horizon));
  for (int k = 0; k < 4; ++k) {
    if (k == 0 && i == 0) continue;  // the initial state is data
    const int p = k == 0 ? 3 * i - 1 : 3 * i + k - 1;
    const double coef = Radau().D(j, k) / (h * horizon);
    for (int n = 0; n < nq_; ++n) {
      a.Add(t, q_index(p) + n, -coef * yq[n]);
      a.Add(t, v_index(p) + n, -coef * mass[n] * yv[n]);
    }
  }
  const double w = sigma * mesh_.interval(i).h * Radau().b[j] / horizon_;
  Eigen::VectorXd gq, gv, gl, gu;
  cost_.RunningGradient(x.segment(q_index(point), nq_), x.segment(v_index(point), nq_),
                        x.segment(lambda_index(point), nl_), ControlAt(x, point), &gq, &gv, &gl,
                        &gu);
  for (int n = 0; n < nq_; ++n) {
    a.Add(t, q_index(point) + n, w * gq[n]);
    a.Add(t, v_index(point) + n, w * gv[n]);
  }
  for (int n = 0; n < nl_; ++n) a.Add(t, lambda_index(point) + n, w * gl[n]);
  for (int b = 0; b < control_.num_active(); ++b)
    for (int n = 0; n < nu_; ++n)
      a.Add(t, control_index() + control_.index(first_basis_[point] + b, n),
            w * basis_[point][b] * gu[n]);
}

// sum_k y_k Hess g_k at the last node. The terminal functions give exact gradients (the
// expressions' dual mode) but no second derivatives: the Hessian is the symmetrised central
// difference of the gradients (relative step 1e-6; an entry whose gradient component does not
// depend on the variable differences to exactly 0, so the pattern's structural zeros hold).
void CollocationNlp::EmitTerminalHessian(const Eigen::VectorXd& x, const Eigen::VectorXd& y) {
  if (nt_ == 0) return;
  const int last = num_points() - 1, n = 2 * nq_;
  Eigen::VectorXd z(n);
  z << x.segment(q_index(last), nq_), x.segment(v_index(last), nq_);
  auto gradient = [&](int k, const Eigen::VectorXd& at) {
    Eigen::VectorXd gq, gv, g(n);
    problem_.terminal_constraints[k].g(at.head(nq_), at.tail(nq_), &gq, &gv);
    g << gq, gv;
    return g;
  };
  Eigen::MatrixXd hess = Eigen::MatrixXd::Zero(n, n);
  for (int k = 0; k < nt_; ++k) {
    const double yk = y[terminal_row(k)];
    for (int b = 0; b < n; ++b) {
      const double step = 1e-6 * std::max(1.0, std::abs(z[b]));
      Eigen::VectorXd plus = z, minus = z;
      plus[b] += step;
      minus[b] -= step;
      hess.col(b) += yk * (gradient(k, plus) - gradient(k, minus)) / (plus[b] - minus[b]);
    }
  }
  hess = 0.5 * (hess + hess.transpose()).eval();
  for (int b = 0; b < n; ++b)
    for (int c = 0; c <= b; ++c) {
      const int rb = b < nq_ ? q_index(last) + b : v_index(last) + b - nq_;
      const int rc = c < nq_ ? q_index(last) + c : v_index(last) + c - nq_;
      hessian_.Add(rb, rc, hess(b, c));
    }
}

// The running cost is a weighted sum of squares: constant diagonal curvature in q, v, lambda,
// and in c the basis products at the stage.
void CollocationNlp::EmitCostHessian(int point, double weight) {
  for (const RunningTerm& t : cost_.running_terms()) {
    for (size_t k = 0; k < t.indices.size(); ++k) {
      const double w = weight * t.weights[k];
      const int n = t.indices[k];
      switch (t.variable) {
        case Variable::kCoordinate: hessian_.AddSymmetric(q_index(point) + n, q_index(point) + n, w); break;
        case Variable::kVelocity: hessian_.AddSymmetric(v_index(point) + n, v_index(point) + n, w); break;
        case Variable::kMultiplier:
          hessian_.AddSymmetric(lambda_index(point) + n, lambda_index(point) + n, w);
          break;
        case Variable::kControl:
          for (int b = 0; b < control_.num_active(); ++b)
            for (int c = 0; c < control_.num_active(); ++c)
              hessian_.AddSymmetric(
                  control_index() + control_.index(first_basis_[point] + b, n),
                  control_index() + control_.index(first_basis_[point] + c, n),
                  w * basis_[point][b] * basis_[point][c]);
          break;
      }
    }
  }
}

}  // namespace collocation
}  // namespace ocp
