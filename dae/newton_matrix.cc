#include "dae/newton_matrix.h"

#include <sunmatrix/sunmatrix_sparse.h>

#include <algorithm>
#include <stdexcept>
#include <utility>

namespace dae {

void FillJacobianBlocks(const DescriptorModel& model, const Eigen::VectorXd& q,
                        const Eigen::VectorXd& v, const Eigen::VectorXd& lambda,
                        const Eigen::VectorXd& u, const Eigen::VectorXd* mu, ModelData* data,
                        JacobianBlocks* b) {
  if (mu)
    model.CalcDerivatives(q, v, lambda, u, *mu, &b->phiT_mu_q, data);
  else
    model.CalcDerivatives(q, v, lambda, u, data);
  if (b->mass.size() != model.nq()) b->mass = model.mass_diagonal();
  // Assign into the existing matrices: same pattern -> no reallocation in steady state.
  b->phi_q = data->phi_q;
  b->phiT_lambda_q = data->phiT_lambda_q;
  b->f_q = data->f_q;
  b->f_v = data->f_v;
  b->phi_q_v_q = data->phi_q_v_q;
  // K = -(Phi_q^T lambda)_q - f_q on the union of both structural patterns (zeros included), so
  // the pattern of K does not depend on the values. The union is built once (Eigen's sparse sum);
  // afterwards the values are refilled in place through the positions of both terms in K.
  const SparseMatrix& h = data->phiT_lambda_q;
  const SparseMatrix& fq = data->f_q;
  const bool same = b->K.rows() == h.rows() && b->K.isCompressed() &&
                    b->k_from_hessian.size() == static_cast<size_t>(h.nonZeros()) &&
                    b->k_from_f_q.size() == static_cast<size_t>(fq.nonZeros());
  if (!same) {
    b->K = -(h + fq);
    b->K.makeCompressed();
    auto positions = [&](const SparseMatrix& a, std::vector<int>* pos) {
      pos->clear();
      for (int j = 0; j < a.outerSize(); ++j)
        for (SparseMatrix::InnerIterator it(a, j); it; ++it) {
          const int* begin = b->K.innerIndexPtr() + b->K.outerIndexPtr()[j];
          const int* end = b->K.innerIndexPtr() + b->K.outerIndexPtr()[j + 1];
          pos->push_back(static_cast<int>(std::lower_bound(begin, end, it.row()) -
                                          b->K.innerIndexPtr()));
        }
    };
    positions(h, &b->k_from_hessian);
    positions(fq, &b->k_from_f_q);
    return;
  }
  double* k = b->K.valuePtr();
  std::fill(k, k + b->K.nonZeros(), 0.0);
  for (int e = 0; e < h.nonZeros(); ++e) k[b->k_from_hessian[e]] -= h.valuePtr()[e];
  for (int e = 0; e < fq.nonZeros(); ++e) k[b->k_from_f_q[e]] -= fq.valuePtr()[e];
}

// ---------------------------------------------------------------------------------------------

BlockSparseAssembler::BlockSparseAssembler(std::vector<int> row_block_sizes,
                                           std::vector<int> col_block_sizes)
    : row_size_(std::move(row_block_sizes)), col_size_(std::move(col_block_sizes)) {
  row_offset_.assign(row_size_.size(), 0);
  col_offset_.assign(col_size_.size(), 0);
  for (size_t i = 0; i < row_size_.size(); ++i) {
    row_offset_[i] = rows_;
    rows_ += row_size_[i];
  }
  for (size_t j = 0; j < col_size_.size(); ++j) {
    col_offset_[j] = cols_;
    cols_ += col_size_[j];
  }
}

void BlockSparseAssembler::AddTerm(Term t) {
  if (t.block_row < 0 || t.block_row >= static_cast<int>(row_size_.size()) || t.block_col < 0 ||
      t.block_col >= static_cast<int>(col_size_.size()))
    throw std::logic_error("BlockSparseAssembler: block index out of range");
  const int br = row_size_[t.block_row], bc = col_size_[t.block_col];
  if (t.kind == Kind::kSparse) {
    const int r = t.transpose ? t.matrix->cols() : t.matrix->rows();
    const int c = t.transpose ? t.matrix->rows() : t.matrix->cols();
    if (r != br || c != bc)
      throw std::logic_error("BlockSparseAssembler: sparse term of size " + std::to_string(r) +
                             "x" + std::to_string(c) + " in a " + std::to_string(br) + "x" +
                             std::to_string(bc) + " block");
  } else {
    if (br != bc)
      throw std::logic_error("BlockSparseAssembler: diagonal term in a non-square block");
    if (t.kind == Kind::kDiagonal && t.diagonal->size() != br)
      throw std::logic_error("BlockSparseAssembler: diagonal of wrong size");
  }
  num_slots_ = std::max(num_slots_, t.slot + 1);
  terms_.push_back(std::move(t));
}

void BlockSparseAssembler::AddSparse(int block_row, int block_col, const SparseMatrix* m,
                                     double sign, bool transpose, int slot) {
  Term t;
  t.block_row = block_row;
  t.block_col = block_col;
  t.kind = Kind::kSparse;
  t.matrix = m;
  t.sign = sign;
  t.transpose = transpose;
  t.slot = slot;
  AddTerm(std::move(t));
}

void BlockSparseAssembler::AddDiagonal(int block_row, int block_col, const Eigen::VectorXd* d,
                                       double sign, int slot) {
  Term t;
  t.block_row = block_row;
  t.block_col = block_col;
  t.kind = Kind::kDiagonal;
  t.diagonal = d;
  t.sign = sign;
  t.slot = slot;
  AddTerm(std::move(t));
}

void BlockSparseAssembler::AddIdentity(int block_row, int block_col, double sign, int slot) {
  Term t;
  t.block_row = block_row;
  t.block_col = block_col;
  t.kind = Kind::kIdentity;
  t.sign = sign;
  t.slot = slot;
  AddTerm(std::move(t));
}

template <typename Visit>
void BlockSparseAssembler::ForEachEntry(const Term& t, Visit&& visit) {
  // Sparse terms only; diagonal and identity terms are handled by their callers.
  int pos = 0;
  const SparseMatrix& m = *t.matrix;
  for (int col = 0; col < m.outerSize(); ++col)
    for (SparseMatrix::InnerIterator it(m, col); it; ++it, ++pos) {
      if (t.transpose)
        visit(static_cast<int>(it.col()), static_cast<int>(it.row()), it.value(), pos);
      else
        visit(static_cast<int>(it.row()), static_cast<int>(it.col()), it.value(), pos);
    }
}

void BlockSparseAssembler::BuildPattern() {
  std::vector<std::pair<int, int>> entries;  // (col, row)
  for (Term& t : terms_) {
    const int r0 = row_offset_[t.block_row], c0 = col_offset_[t.block_col];
    if (t.kind == Kind::kSparse) {
      t.source_entries.clear();
      ForEachEntry(t, [&](int r, int c, double, int) {
        entries.emplace_back(c0 + c, r0 + r);
        // Remember the source's (col, row) in storage order to recognise an unchanged pattern.
        t.source_entries.push_back(t.transpose ? r : c);
        t.source_entries.push_back(t.transpose ? c : r);
      });
    } else {
      for (int i = 0; i < row_size_[t.block_row]; ++i) entries.emplace_back(c0 + i, r0 + i);
    }
  }
  std::sort(entries.begin(), entries.end());
  entries.erase(std::unique(entries.begin(), entries.end()), entries.end());
  col_start_.assign(cols_ + 1, 0);
  row_index_.resize(entries.size());
  for (size_t k = 0; k < entries.size(); ++k) {
    ++col_start_[entries[k].first + 1];
    row_index_[k] = entries[k].second;
  }
  for (int j = 0; j < cols_; ++j) col_start_[j + 1] += col_start_[j];
  for (Term& t : terms_) {
    const int r0 = row_offset_[t.block_row], c0 = col_offset_[t.block_col];
    t.dest.clear();
    if (t.kind == Kind::kSparse) {
      ForEachEntry(t, [&](int r, int c, double, int) { t.dest.push_back(Find(r0 + r, c0 + c)); });
      t.source_outer.clear();
      t.source_inner.clear();
      if (t.matrix->isCompressed()) {
        const SparseMatrix& m = *t.matrix;
        t.source_outer.assign(m.outerIndexPtr(), m.outerIndexPtr() + m.outerSize() + 1);
        t.source_inner.assign(m.innerIndexPtr(), m.innerIndexPtr() + m.nonZeros());
      }
    } else {
      for (int i = 0; i < row_size_[t.block_row]; ++i) t.dest.push_back(Find(r0 + i, c0 + i));
    }
  }
}

int BlockSparseAssembler::Find(int row, int col) const {
  if (col < 0 || col >= cols_ || col_start_.empty()) return -1;
  const auto begin = row_index_.begin() + col_start_[col];
  const auto end = row_index_.begin() + col_start_[col + 1];
  const auto it = std::lower_bound(begin, end, row);
  return (it != end && *it == row) ? static_cast<int>(it - row_index_.begin()) : -1;
}

bool BlockSparseAssembler::Fill(const double* slot_values, double* values,
                                std::string* error) const {
  std::fill(values, values + nnz(), 0.0);
  for (size_t k = 0; k < terms_.size(); ++k) {
    const Term& t = terms_[k];
    const double s = t.sign * (t.slot >= 0 ? slot_values[t.slot] : 1.0);
    if (t.kind != Kind::kSparse) {
      for (size_t i = 0; i < t.dest.size(); ++i)
        values[t.dest[i]] += s * (t.kind == Kind::kDiagonal ? (*t.diagonal)[i] : 1.0);
      continue;
    }
    const SparseMatrix& src = *t.matrix;
    if (src.isCompressed() && !t.source_outer.empty() &&
        static_cast<size_t>(src.nonZeros()) == t.source_inner.size() &&
        static_cast<size_t>(src.outerSize() + 1) == t.source_outer.size() &&
        std::equal(t.source_outer.begin(), t.source_outer.end(), src.outerIndexPtr()) &&
        std::equal(t.source_inner.begin(), t.source_inner.end(), src.innerIndexPtr())) {
      // Unchanged structure: straight scatter of the value array.
      const double* v = src.valuePtr();
      const int* dest = t.dest.data();
      for (size_t e = 0; e < t.source_inner.size(); ++e) values[dest[e]] += s * v[e];
      continue;
    }
    const int r0 = row_offset_[t.block_row], c0 = col_offset_[t.block_col];
    const int stored = static_cast<int>(t.dest.size());
    bool ok = true;
    ForEachEntry(t, [&](int r, int c, double value, int pos) {
      if (!ok) return;
      const int sr = t.transpose ? c : r, sc = t.transpose ? r : c;  // source (row, col)
      int d;
      if (pos < stored && t.source_entries[2 * pos] == sc && t.source_entries[2 * pos + 1] == sr)
        d = t.dest[pos];
      else
        d = Find(r0 + r, c0 + c);  // the source's pattern changed: look the entry up
      if (d < 0) {
        ok = false;
        if (error)
          *error = "Newton matrix: entry (" + std::to_string(r0 + r) + ", " +
                   std::to_string(c0 + c) + ") of term " + std::to_string(k) +
                   " lies outside the pattern built at the first evaluation";
        return;
      }
      values[d] += s * value;
    });
    if (!ok) return false;
  }
  return true;
}

bool BlockSparseAssembler::FillSunMatrix(const double* slot_values, SUNMatrix A,
                                         std::string* error) const {
  if (SUNSparseMatrix_SparseType(A) != CSC_MAT || SUNSparseMatrix_Rows(A) != rows_ ||
      SUNSparseMatrix_Columns(A) != cols_ || SUNSparseMatrix_NNZ(A) < nnz()) {
    if (error) *error = "Newton matrix: SUNMatrix has the wrong shape or capacity";
    return false;
  }
  sunindextype* colptr = SUNSparseMatrix_IndexPointers(A);
  sunindextype* rowval = SUNSparseMatrix_IndexValues(A);
  for (int j = 0; j <= cols_; ++j) colptr[j] = col_start_[j];
  for (int k = 0; k < nnz(); ++k) rowval[k] = row_index_[k];
  return Fill(slot_values, SUNSparseMatrix_Data(A), error);
}

SparseMatrix BlockSparseAssembler::ToEigen(const double* slot_values) const {
  std::vector<double> values(nnz());
  std::string error;
  if (!Fill(slot_values, values.data(), &error)) throw std::logic_error(error);
  SparseMatrix m(rows_, cols_);
  std::vector<Eigen::Triplet<double>> trip;
  trip.reserve(nnz());
  for (int j = 0; j < cols_; ++j)
    for (int k = col_start_[j]; k < col_start_[j + 1]; ++k)
      trip.emplace_back(row_index_[k], j, values[k]);
  m.setFromTriplets(trip.begin(), trip.end());
  return m;
}

void ForwardResidual(const DescriptorModel& model, bool ggl,
                     const Eigen::Ref<const Eigen::VectorXd>& y,
                     const Eigen::Ref<const Eigen::VectorXd>& yp, const Eigen::VectorXd& u,
                     ModelData* data, Eigen::Ref<Eigen::VectorXd> r) {
  const int nq = model.nq(), nl = model.nlambda();
  const auto q = y.segment(0, nq), v = y.segment(nq, nq), lambda = y.segment(2 * nq, nl);
  // Values and Phi_q only: no second derivatives, no allocation.
  model.CalcResidualTerms(q, v, u, data);
  const Eigen::VectorXd& mass = model.mass_diagonal();
  const SparseMatrix& g = data->phi_q;  // compressed column-major, nl x nq
  const int* outer = g.outerIndexPtr();
  const int* inner = g.innerIndexPtr();
  const double* val = g.valuePtr();
  const double* mu = ggl ? y.data() + 2 * nq + nl : nullptr;
  for (int j = 0; j < nq; ++j) {
    // Column j of G: (G^T lambda)_j and (G^T mu)_j.
    double gl = 0.0, gm = 0.0;
    for (int e = outer[j]; e < outer[j + 1]; ++e) {
      gl += val[e] * lambda[inner[e]];
      if (ggl) gm += val[e] * mu[inner[e]];
    }
    r[j] = yp[j] - v[j] + gm;
    r[nq + j] = mass[j] * yp[nq + j] - gl - data->f[j];
  }
  r.segment(2 * nq, nl) = data->phi;
  if (ggl) {
    auto gv = r.segment(2 * nq + nl, nl);
    gv.setZero();
    for (int j = 0; j < nq; ++j)
      for (int e = outer[j]; e < outer[j + 1]; ++e) gv[inner[e]] += val[e] * v[j];
  }
}

// ---------------------------------------------------------------------------------------------

ForwardNewtonMatrix::ForwardNewtonMatrix(const JacobianBlocks* b, int nq, int nlambda, bool ggl) {
  std::vector<int> sizes = {nq, nq, nlambda};
  if (ggl) sizes.push_back(nlambda);
  assembler_ = BlockSparseAssembler(sizes, sizes);
  constexpr int kC = 0;  // slot of c_j
  enum { kQ = 0, kV = 1, kL = 2, kMu = 3 };
  // F1 = q' - v (+ G^T mu)
  assembler_.AddIdentity(kQ, kQ, 1.0, kC);
  assembler_.AddIdentity(kQ, kV, -1.0);
  // F2 = M v' - G^T lambda - f
  assembler_.AddSparse(kV, kQ, &b->K);
  assembler_.AddDiagonal(kV, kV, &b->mass, 1.0, kC);
  assembler_.AddSparse(kV, kV, &b->f_v, -1.0);
  assembler_.AddSparse(kV, kL, &b->phi_q, -1.0, /*transpose=*/true);
  // F3 = Phi
  assembler_.AddSparse(kL, kQ, &b->phi_q);
  if (ggl) {
    assembler_.AddSparse(kQ, kQ, &b->phiT_mu_q);
    assembler_.AddSparse(kQ, kMu, &b->phi_q, 1.0, /*transpose=*/true);
    // F4 = G v
    assembler_.AddSparse(kMu, kQ, &b->phi_q_v_q);
    assembler_.AddSparse(kMu, kV, &b->phi_q);
  }
  assembler_.BuildPattern();
}

}  // namespace dae
