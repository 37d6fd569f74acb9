// The adjoint DAE of the descriptor equations (docs/design.md §4.1), for either formulation, built
// from the forward Jacobian blocks (dae/newton_matrix.h) and nothing else.
//
// Forward residual F(y', y, u) = 0, y = [q, v, lambda] (kIndex3) or [q, v, lambda, mu] (kGGL):
//     F1 = q' - v [+ Phi_q^T mu],  F2 = M v' - Phi_q^T lambda - f,  F3 = Phi  [, F4 = Phi_q v].
// With the Lagrangian L = J + integral a^T F dt (a has the layout of y), stationarity in y gives
//
//     FB(a', a) := F_y'^T a' - F_y^T a - g_y^T = 0,         F_y' = diag(I, M, 0 [, 0]),
//
// written out (G = Phi_q, K = -(Phi_q^T lambda)_q - f_q, Gv_q = (Phi_q v)_q, Gmu_q = (Phi_q^T mu)_q;
// the bracketed parts are GGL only):
//     FB_q   = a_q' [- Gmu_q^T a_q] - K^T a_v - G^T a_lambda [- Gv_q^T a_mu] - g_q^T
//     FB_v   = M a_v' + a_q + f_v^T a_v [- G^T a_mu]                         - g_v^T
//     FB_lam = G a_v - g_lambda^T
//    [FB_mu  = -G a_q]
// and its IDAS backward Newton matrix dFB/da + cjB dFB/da' = -(F_y - cjB F_y')^T: the forward
// Newton matrix transposed with the sign of the c-term changed. Both the residual and this matrix
// are generated from ONE table of forward terms (the one in dae/newton_matrix.h); the table is
// checked against dae::ForwardNewtonMatrix in the tests, so forward and adjoint cannot drift.
//
// The control enters through F_u = [0, -B, 0 (, 0)], so dJ/dc_k = integral (g_u - a_v^T B) phi_k.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>
#include <sundials/sundials_matrix.h>

#include "dae/descriptor_model.h"
#include "dae/integrator_options.h"
#include "dae/newton_matrix.h"
#include "ocp/adjoint/augmented_system.h"
#include "ocp/problem/cost_terms.h"

namespace ocp {

class AdjointDae {
 public:
  AdjointDae(const dae::DescriptorModel& model, dae::Formulation formulation,
             const CostFunctional& cost);
  AdjointDae(const AdjointDae&) = delete;
  AdjointDae& operator=(const AdjointDae&) = delete;

  const dae::DescriptorModel& model() const { return model_; }
  dae::Formulation formulation() const { return formulation_; }
  bool ggl() const { return formulation_ == dae::Formulation::kGGL; }
  int nq() const { return nq_; }
  int nlambda() const { return nl_; }
  // Layout of a (= layout of the forward y).
  int size() const { return ggl() ? 2 * nq_ + 2 * nl_ : 2 * nq_ + nl_; }
  int offset_v() const { return nq_; }
  int offset_lambda() const { return 2 * nq_; }
  int offset_mu() const { return ggl() ? 2 * nq_ + nl_ : -1; }

  // Evaluates the forward blocks and the cost gradient at the forward point y = [q, v, lambda
  // (, mu)] (a forward IDAS vector) with control u. Must precede Residual/FillJacobian.
  // With recompute_lambda, lambda is not taken from y but from the augmented system at (q, v, u)
  // (ForwardLambda, augmented_system.h): the adjoint (index 2 in a_mu for GGL, index 3 in
  // a_lambda) effectively differentiates g_lambda(lambda(t)), and IDAS's interpolated lambda is
  // too rough for that: it costs many more backward steps (docs/design.md §2.5).
  void SetForwardPoint(const double* y, const Eigen::VectorXd& u);
  void SetForwardPoint(const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                       const Eigen::VectorXd& lambda, const Eigen::VectorXd* mu,
                       const Eigen::VectorXd& u);

  // The multipliers the adjoint uses at (q, v, u): the augmented system's with recompute_lambda,
  // else `lambda` itself.
  Eigen::VectorXd ForwardLambda(const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                                const Eigen::VectorXd& lambda, const Eigen::VectorXd& u);
  AugmentedSystem& augmented() { return augmented_; }
  bool recompute_lambda = true;

  // out = FB(a_dot, a) at the current forward point (arrays of size()).
  void Residual(const double* a, const double* a_dot, double* out) const;
  // -(F_y - cj F_y')^T into a CSC SUNMatrix (capacity >= nnz()).
  bool FillJacobian(double cj, SUNMatrix jac, std::string* error) const;
  int nnz() const { return backward_.nnz(); }

  // For tests: the backward Newton matrix, and the forward one F_y + c F_y' from the same table.
  dae::SparseMatrix BackwardMatrix(double cj) const { return backward_.ToEigen(&cj); }
  dae::SparseMatrix ForwardMatrix(double c) const { return forward_.ToEigen(&c); }

  const dae::JacobianBlocks& blocks() const { return blocks_; }
  dae::ModelData* data() { return &data_; }
  // Cost gradient at the current forward point.
  const Eigen::VectorXd& g_q() const { return g_q_; }
  const Eigen::VectorXd& g_v() const { return g_v_; }
  const Eigen::VectorXd& g_lambda() const { return g_lambda_; }
  const Eigen::VectorXd& g_u() const { return g_u_; }
  // d/dt g_lambda^T along the forward solution, given lambda'.
  Eigen::VectorXd LambdaGradientRate(const Eigen::VectorXd& lambda_dot) const {
    return cost_.LambdaGradientRate(lambda_dot);
  }
  const CostFunctional& cost() const { return cost_; }

 private:
  // One term of the forward Newton matrix: at block (row, col), sign * X or sign * X^T, where X
  // is a sparse block, the mass diagonal or the identity; c_term: multiplied by c (from F_y').
  struct Term {
    int row = 0, col = 0;
    const dae::SparseMatrix* matrix = nullptr;
    const Eigen::VectorXd* diagonal = nullptr;  // neither: identity
    double sign = 1.0;
    bool transpose = false;
    bool c_term = false;
  };
  void AddForwardTerm(Term t) { terms_.push_back(t); }
  int BlockOffset(int b) const;
  int BlockSize(int b) const;

  const dae::DescriptorModel& model_;
  dae::Formulation formulation_;
  const CostFunctional& cost_;
  int nq_, nl_;
  dae::ModelData data_;
  AugmentedSystem augmented_;
  dae::JacobianBlocks blocks_;
  Eigen::VectorXd mu_zero_;
  std::vector<Term> terms_;
  dae::BlockSparseAssembler forward_, backward_;
  Eigen::VectorXd g_q_, g_v_, g_lambda_, g_u_;
  Eigen::VectorXd yq_, yv_, yl_, ylam_, ymu_;  // SetForwardPoint(y) workspaces
};

}  // namespace ocp
