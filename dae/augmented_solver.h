// The augmented (saddle-point) system of the descriptor equations at (q, v) and control u
// (Suh eq. 4.15, docs/design.md §2.2):
//
//     [ M      -Phi_q^T ] [ a      ]   [ f               ]
//     [ Phi_q   0       ] [ lambda ] = [ -(Phi_q v)_q v  ]
//
// solved through the Schur complement S = Phi_q M^-1 Phi_q^T: S lambda = -(Phi_q v)_q v -
// Phi_q M^-1 f, a = M^-1 (f + Phi_q^T lambda). S is refilled in place on the pattern fixed at
// construction (a precomputed list of products G_ik m_k^-1 G_jk) and factorized by a sparse
// LDL^T analysed once, so a call costs O(nnz) (banded S for chains) — for callers that solve it
// at every step: running costs with the augmented-system multipliers, restarts of the
// integration. (consistent_state.h's free functions do the same from scratch, with the
// rank-revealing diagnostics for user input.)
#pragma once

#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCholesky>

#include "dae/descriptor_model.h"

namespace dae {

class AugmentedSolver {
 public:
  explicit AugmentedSolver(const DescriptorModel& model);

  // lambda and (when non-null) a at (q, v, u). False when S is numerically singular (a pivot of
  // its LDL^T below 1e-14 of the largest: Phi_q lost full row rank); lambda, a unchanged then.
  bool Solve(const Eigen::VectorXd& q, const Eigen::VectorXd& v, const Eigen::VectorXd& u,
             Eigen::VectorXd* lambda, Eigen::VectorXd* a);

  // Moves a state near the constraint manifold onto it: M-weighted Gauss-Newton steps
  // dq = -M^-1 G^T S^-1 Phi until |Phi|_inf <= tolerance, then dv = -M^-1 G^T S^-1 G v (exact:
  // the M-weighted projection onto Phi_q v = 0), then Solve. For states that are consistent up
  // to the integration error (restarts), not for user input (ProjectToConsistentState checks
  // and names what is wrong). False when S is singular or Phi does not fall below the
  // tolerance within max_iterations.
  bool Project(double tolerance, int max_iterations, const Eigen::VectorXd& u, Eigen::VectorXd* q,
               Eigen::VectorXd* v, Eigen::VectorXd* lambda, Eigen::VectorXd* a);

  // The model evaluated at the last Solve or Project (phi, f, phi_q, phi_q_v_q, ...).
  const ModelData& data() const { return data_; }

 private:
  // Evaluates the model at (q, v, u) and, when refactor, refills and factorizes S.
  bool Evaluate(const Eigen::VectorXd& q, const Eigen::VectorXd& v, const Eigen::VectorXd& u,
                bool refactor);
  // x = M^-1 G^T S^-1 r with the current factorization.
  void CorrectionFrom(const Eigen::VectorXd& r, Eigen::VectorXd* x);
  void SolveMultipliers(const Eigen::VectorXd& v, Eigen::VectorXd* lambda, Eigen::VectorXd* a);

  struct Product {
    int dest;  // value index in s_
    int a, b;  // value indices in phi_q
    int k;     // coordinate: the factor m_k^-1
  };
  const DescriptorModel& model_;
  ModelData data_;
  Eigen::VectorXd minv_, zero_lambda_, rhs_, nu_, work_;
  SparseMatrix s_;
  std::vector<Product> products_;
  Eigen::SimplicialLDLT<SparseMatrix> ldlt_;
};

}  // namespace dae
