#include "ocp/adjoint/adjoint_dae.h"

namespace ocp {

AdjointDae::AdjointDae(const dae::DescriptorModel& model, dae::Formulation formulation,
                       const CostFunctional& cost)
    : model_(model), formulation_(formulation), cost_(cost), nq_(model.nq()),
      nl_(model.nlambda()), data_(model.CreateData()), augmented_(model) {
  // Fill the blocks once so that every pattern exists before the assemblers are built.
  mu_zero_ = Eigen::VectorXd::Zero(nl_);
  SetForwardPoint(model.InitialPositions(), model.InitialVelocities(),
                  Eigen::VectorXd::Zero(nl_), ggl() ? &mu_zero_ : nullptr,
                  Eigen::VectorXd::Zero(model.nu()));

  // The forward Newton matrix F_y + c F_y' term by term, exactly as in dae/newton_matrix.h.
  const auto& b = blocks_;
  enum { kQ = 0, kV = 1, kL = 2, kMu = 3 };
  AddForwardTerm({kQ, kQ, nullptr, nullptr, 1.0, false, true});         // F1: c I
  AddForwardTerm({kQ, kV, nullptr, nullptr, -1.0, false, false});       // F1: -I
  if (ggl()) {
    AddForwardTerm({kQ, kQ, &b.phiT_mu_q, nullptr, 1.0, false, false});  // F1: Gmu_q
    AddForwardTerm({kQ, kMu, &b.phi_q, nullptr, 1.0, true, false});     // F1: G^T
  }
  AddForwardTerm({kV, kQ, &b.K, nullptr, 1.0, false, false});           // F2: K
  AddForwardTerm({kV, kV, nullptr, &b.mass, 1.0, false, true});         // F2: c M
  AddForwardTerm({kV, kV, &b.f_v, nullptr, -1.0, false, false});        // F2: -f_v
  AddForwardTerm({kV, kL, &b.phi_q, nullptr, -1.0, true, false});       // F2: -G^T
  AddForwardTerm({kL, kQ, &b.phi_q, nullptr, 1.0, false, false});       // F3: G
  if (ggl()) {
    AddForwardTerm({kMu, kQ, &b.phi_q_v_q, nullptr, 1.0, false, false});  // F4: Gv_q
    AddForwardTerm({kMu, kV, &b.phi_q, nullptr, 1.0, false, false});      // F4: G
  }

  std::vector<int> sizes = {nq_, nq_, nl_};
  if (ggl()) sizes.push_back(nl_);
  forward_ = dae::BlockSparseAssembler(sizes, sizes);
  backward_ = dae::BlockSparseAssembler(sizes, sizes);
  for (const Term& t : terms_) {
    const int slot = t.c_term ? 0 : -1;
    // Backward: -(F_y - c F_y')^T, i.e. transposed position and operand; the sign flips for the
    // F_y terms and stays for the c-terms.
    const double bsign = t.c_term ? t.sign : -t.sign;
    if (t.matrix) {
      forward_.AddSparse(t.row, t.col, t.matrix, t.sign, t.transpose, slot);
      backward_.AddSparse(t.col, t.row, t.matrix, bsign, !t.transpose, slot);
    } else if (t.diagonal) {
      forward_.AddDiagonal(t.row, t.col, t.diagonal, t.sign, slot);
      backward_.AddDiagonal(t.col, t.row, t.diagonal, bsign, slot);
    } else {
      forward_.AddIdentity(t.row, t.col, t.sign, slot);
      backward_.AddIdentity(t.col, t.row, bsign, slot);
    }
  }
  forward_.BuildPattern();
  backward_.BuildPattern();
}

int AdjointDae::BlockOffset(int b) const { return b == 0 ? 0 : b == 1 ? nq_ : 2 * nq_ + (b - 2) * nl_; }
int AdjointDae::BlockSize(int b) const { return b < 2 ? nq_ : nl_; }

Eigen::VectorXd AdjointDae::ForwardLambda(const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                                          const Eigen::VectorXd& lambda,
                                          const Eigen::VectorXd& u) {
  if (!recompute_lambda) return lambda;
  Eigen::VectorXd out;
  augmented_.Solve(q, v, u, &out, nullptr);
  return out;
}

void AdjointDae::SetForwardPoint(const double* y, const Eigen::VectorXd& u) {
  // Copies into workspaces of fixed size: no allocation at the backward residual points.
  yq_ = Eigen::Map<const Eigen::VectorXd>(y, nq_);
  yv_ = Eigen::Map<const Eigen::VectorXd>(y + nq_, nq_);
  yl_ = Eigen::Map<const Eigen::VectorXd>(y + 2 * nq_, nl_);
  if (recompute_lambda) {
    ylam_ = yl_;
    augmented_.Solve(yq_, yv_, u, &ylam_, nullptr);
  }
  const Eigen::VectorXd& lambda = recompute_lambda ? ylam_ : yl_;
  if (ggl()) {
    ymu_ = Eigen::Map<const Eigen::VectorXd>(y + 2 * nq_ + nl_, nl_);
    SetForwardPoint(yq_, yv_, lambda, &ymu_, u);
  } else {
    SetForwardPoint(yq_, yv_, lambda, nullptr, u);
  }
}

void AdjointDae::SetForwardPoint(const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                                 const Eigen::VectorXd& lambda, const Eigen::VectorXd* mu,
                                 const Eigen::VectorXd& u) {
  if (ggl() && !mu) mu = &mu_zero_;
  dae::FillJacobianBlocks(model_, q, v, lambda, u, ggl() ? mu : nullptr, &data_, &blocks_);
  cost_.RunningGradient(q, v, lambda, u, &g_q_, &g_v_, &g_lambda_, &g_u_);
}

void AdjointDae::Residual(const double* a_ptr, const double* a_dot_ptr, double* out_ptr) const {
  const int n = size();
  Eigen::Map<const Eigen::VectorXd> a(a_ptr, n), a_dot(a_dot_ptr, n);
  Eigen::Map<Eigen::VectorXd> out(out_ptr, n);
  out.setZero();
  // FB_col += (c-term ? +a'_row : -a_row) contracted with the term, transposed.
  for (const Term& t : terms_) {
    const auto x = t.c_term ? a_dot.segment(BlockOffset(t.row), BlockSize(t.row))
                            : a.segment(BlockOffset(t.row), BlockSize(t.row));
    auto dst = out.segment(BlockOffset(t.col), BlockSize(t.col));
    const double s = t.c_term ? t.sign : -t.sign;
    if (t.matrix) {
      if (t.transpose)
        dst.noalias() += s * (*t.matrix * x);
      else
        dst.noalias() += s * (t.matrix->transpose() * x);
    } else if (t.diagonal) {
      dst += s * t.diagonal->cwiseProduct(x);
    } else {
      dst += s * x;
    }
  }
  out.segment(0, nq_) -= g_q_;
  out.segment(nq_, nq_) -= g_v_;
  out.segment(2 * nq_, nl_) -= g_lambda_;
}

bool AdjointDae::FillJacobian(double cj, SUNMatrix jac, std::string* error) const {
  return backward_.FillSunMatrix(&cj, jac, error);
}

}  // namespace ocp
