// The sparse Newton matrices of the descriptor equations, assembled from one set of Jacobian
// blocks ("mirrored Jacobian blocks", docs/design.md §2.1, §4.1): the forward matrix
// dF/dy + c_j dF/dy' of either formulation and, in ocp::, the backward (adjoint) matrix are
// different arrangements of the same blocks, so no Jacobian is written twice.
//
// Blocks at one point (q, v, lambda[, mu], u), M = diag(m) constant:
//   G    = Phi_q                                   nlambda x nq
//   K    = (M v')_q - (Phi_q^T lambda)_q - f_q
//        = -(Phi_q^T lambda)_q - f_q               nq x nq   (M constant)
//   f_v                                            nq x nq
//   Gv_q = (Phi_q v)_q                             nlambda x nq
//   Gmu_q = (Phi_q^T mu)_q                         nq x nq   (GGL only)
//
// Forward, index 3, y = [q, v, lambda]:
//   [ c I      -I          0     ]
//   [ K        c M - f_v   -G^T  ]
//   [ G        0           0     ]
// Forward, GGL, y = [q, v, lambda, mu] (F1 = q' - v + G^T mu, F4 = G v):
//   [ c I + Gmu_q  -I          0     G^T ]
//   [ K            c M - f_v   -G^T  0   ]
//   [ G            0           0     0   ]
//   [ Gv_q         G           0     0   ]
// Backward (adjoint in Suh's second-order form, docs/design.md §4.1), yB = [p_q, r, p_lambda]:
//   [ c M + f_v^T  -I    0    ]
//   [ K^T          c I   G^T  ]
//   [ G            0     0    ]
//
// BlockSparseAssembler builds the compressed-column (CSC) pattern of such a block matrix once and
// refills only the values afterwards (KLU keeps its symbolic factorization across refills).
#pragma once

#include <sundials/sundials_matrix.h>

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <string>
#include <vector>

#include "dae/descriptor_model.h"

namespace dae {

// The Jacobian blocks listed above, evaluated at one point. Filled by FillJacobianBlocks; the
// sparsity patterns are those the model fixed at Finalize (plus unions for K), so an assembler
// built on one JacobianBlocks can be refilled from later evaluations of the same object.
struct JacobianBlocks {
  Eigen::VectorXd mass;        // diag(M), nq
  SparseMatrix phi_q;          // G
  SparseMatrix phiT_lambda_q;  // (Phi_q^T lambda)_q, as the model gives it
  SparseMatrix f_q;            // f_q, as the model gives it
  SparseMatrix f_v;            // f_v
  SparseMatrix phi_q_v_q;      // (Phi_q v)_q
  SparseMatrix K;              // -(Phi_q^T lambda)_q - f_q
  SparseMatrix phiT_mu_q;      // (Phi_q^T mu)_q, only when FillJacobianBlocks got a mu
  // Positions of the entries of phiT_lambda_q and f_q (storage order) in K: K is refilled in
  // place once its pattern is built.
  std::vector<int> k_from_hessian, k_from_f_q;
};

// Evaluates the model's derivatives at (q, v, lambda, u) into blocks (data is the model's
// workspace; its values phi and f are filled too). mu may be null (index 3 / adjoint).
void FillJacobianBlocks(const DescriptorModel& model, const Eigen::VectorXd& q,
                        const Eigen::VectorXd& v, const Eigen::VectorXd& lambda,
                        const Eigen::VectorXd& u, const Eigen::VectorXd* mu, ModelData* data,
                        JacobianBlocks* blocks);

// Assembles sum_k sign_k * scale_k * B_k into a block matrix, where each term B_k sits at
// (block row, block col) and is a sparse matrix (optionally transposed), a diagonal vector or the
// identity. Terms at the same position add. Scales are "slots": a term with slot s is multiplied
// by slot_values[s] at fill time (c_j of the Newton matrix, for instance); slot -1 means 1.
// The sources are referenced, not copied: they must outlive the assembler and keep their
// addresses; their values may change between fills, and so may their patterns as long as every
// entry stays inside the pattern built by BuildPattern (checked; Fill reports a violation).
class BlockSparseAssembler {
 public:
  BlockSparseAssembler() = default;
  BlockSparseAssembler(std::vector<int> row_block_sizes, std::vector<int> col_block_sizes);

  void AddSparse(int block_row, int block_col, const SparseMatrix* m, double sign = 1.0,
                 bool transpose = false, int slot = -1);
  void AddDiagonal(int block_row, int block_col, const Eigen::VectorXd* d, double sign = 1.0,
                   int slot = -1);
  // sign * I (the block must be square).
  void AddIdentity(int block_row, int block_col, double sign = 1.0, int slot = -1);

  // Builds the CSC pattern from the current patterns of the sparse sources (all their
  // structural entries, zeros included) and the diagonals.
  void BuildPattern();

  int rows() const { return rows_; }
  int cols() const { return cols_; }
  int nnz() const { return static_cast<int>(row_index_.size()); }
  int num_slots() const { return num_slots_; }
  const std::vector<int>& col_start() const { return col_start_; }  // cols + 1
  const std::vector<int>& row_index() const { return row_index_; }  // nnz

  // Writes the values (nnz, in pattern order) for the given slot values. Returns false with a
  // message if a source has an entry outside the pattern or a source changed size.
  bool Fill(const double* slot_values, double* values, std::string* error) const;

  // Writes pattern and values into a SUNDIALS CSC sparse matrix of at least nnz() capacity.
  // (IDAS zeroes the whole matrix, pattern included, before calling the Jacobian function, so
  // the pattern is written every time; it is the same pattern, so KLU's analysis stays valid.)
  bool FillSunMatrix(const double* slot_values, SUNMatrix A, std::string* error) const;

  // The assembled matrix as an Eigen sparse matrix (tests, derivative checks).
  SparseMatrix ToEigen(const double* slot_values) const;

 private:
  enum class Kind { kSparse, kDiagonal, kIdentity };
  struct Term {
    int block_row = 0, block_col = 0;
    Kind kind = Kind::kSparse;
    const SparseMatrix* matrix = nullptr;
    const Eigen::VectorXd* diagonal = nullptr;
    double sign = 1.0;
    bool transpose = false;
    int slot = -1;
    // Pattern map, built by BuildPattern: destination index of each source entry (in the
    // source's storage order), and the source's (col, row) pairs it was built from.
    std::vector<int> dest;
    std::vector<int> source_entries;
    // The source's compressed structure at BuildPattern: when it is unchanged (the usual case)
    // Fill scatters the value array directly through dest.
    std::vector<int> source_outer, source_inner;
  };
  void AddTerm(Term t);
  // Destination index of global (row, col), or -1 if not in the pattern.
  int Find(int row, int col) const;
  // Visits the entries of term t as (local row, local col, value, storage position).
  template <typename Visit>
  static void ForEachEntry(const Term& t, Visit&& visit);

  std::vector<int> row_offset_, col_offset_, row_size_, col_size_;
  int rows_ = 0, cols_ = 0, num_slots_ = 0;
  std::vector<Term> terms_;
  std::vector<int> col_start_, row_index_;
};

// The forward residual F(t, y, y') of one formulation (layout above; ggl adds mu and F4), with
// u = u(t) given. data is the model's workspace. This is the residual IDAS integrates.
void ForwardResidual(const DescriptorModel& model, bool ggl,
                     const Eigen::Ref<const Eigen::VectorXd>& y,
                     const Eigen::Ref<const Eigen::VectorXd>& yp, const Eigen::VectorXd& u,
                     ModelData* data, Eigen::Ref<Eigen::VectorXd> r);

// The forward Newton matrix dF/dy + c_j dF/dy' of one formulation (layout above), refilled from
// `blocks` (which the caller re-evaluates with FillJacobianBlocks at each Jacobian call).
class ForwardNewtonMatrix {
 public:
  // ggl: with the mu block row and column. blocks must have been filled once (patterns).
  ForwardNewtonMatrix(const JacobianBlocks* blocks, int nq, int nlambda, bool ggl);
  const BlockSparseAssembler& assembler() const { return assembler_; }
  int size() const { return assembler_.rows(); }
  int nnz() const { return assembler_.nnz(); }
  bool Fill(double c_j, SUNMatrix A, std::string* error) const {
    return assembler_.FillSunMatrix(&c_j, A, error);
  }
  SparseMatrix ToEigen(double c_j) const { return assembler_.ToEigen(&c_j); }

 private:
  BlockSparseAssembler assembler_;
};

}  // namespace dae
