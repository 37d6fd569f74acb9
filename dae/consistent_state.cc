#include "dae/consistent_state.h"

#include <Eigen/Dense>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "common/format_number.h"
#include "common/input_error.h"

namespace dae {
namespace {

const char* kWhere = "initial state";

// Sizes of corrections in messages: three significant digits.
std::string Format(double x) { return common::FormatShort(x, 3); }

std::vector<int> FreeIndices(int n, const std::vector<int>& held, const char* what) {
  std::vector<char> is_held(n, 0);
  for (int i : held) {
    if (i < 0 || i >= n)
      throw common::InputError(kWhere, std::string("held ") + what + " index " + std::to_string(i) +
                                   " out of range [0, " + std::to_string(n) + ")");
    is_held[i] = 1;
  }
  std::vector<int> free;
  for (int i = 0; i < n; ++i)
    if (!is_held[i]) free.push_back(i);
  return free;
}

// Columns `cols` of a dense matrix.
Eigen::MatrixXd Columns(const Eigen::MatrixXd& a, const std::vector<int>& cols) {
  Eigen::MatrixXd out(a.rows(), cols.size());
  for (size_t j = 0; j < cols.size(); ++j) out.col(j) = a.col(cols[j]);
  return out;
}

// Pivots of the sparse LDL^T of S below this fraction of the largest (or not positive): the
// rows may be dependent; the dense rank-revealing path decides and names the joint.
constexpr double kPivotRatio = 1e-14;

// S x = b with S = G_F diag(minv_f) G_F^T by a sparse LDL^T (S is banded for chains: linear in
// the number of bodies). False when S looks singular.
bool SparseSchurSolve(const SparseMatrix& gf, const Eigen::VectorXd& minv_f,
                      const Eigen::VectorXd& b, Eigen::VectorXd* x) {
  const SparseMatrix s = gf * minv_f.asDiagonal() * SparseMatrix(gf.transpose());
  Eigen::SimplicialLDLT<SparseMatrix> ldlt(s);
  if (ldlt.info() != Eigen::Success) return false;
  const Eigen::VectorXd d = ldlt.vectorD();
  if (d.size() > 0 && !(d.minCoeff() > kPivotRatio * d.cwiseAbs().maxCoeff())) return false;
  *x = ldlt.solve(b);
  return ldlt.info() == Eigen::Success && x->allFinite();
}

// Columns `cols` of a sparse matrix.
SparseMatrix SparseColumns(const SparseMatrix& a, const std::vector<int>& cols) {
  SparseMatrix out(a.rows(), static_cast<int>(cols.size()));
  int nnz = 0;
  for (int c : cols) nnz += a.outerIndexPtr()[c + 1] - a.outerIndexPtr()[c];
  out.reserve(nnz);
  for (size_t j = 0; j < cols.size(); ++j) {
    out.startVec(static_cast<int>(j));
    for (SparseMatrix::InnerIterator it(a, cols[j]); it; ++it)
      out.insertBack(static_cast<int>(it.row()), static_cast<int>(j)) = it.value();
  }
  out.finalize();
  return out;
}

// Solves the M-weighted minimum-norm problem  min 1/2 d^T M_F d  s.t.  G_F d = b  for the free
// coordinates F: d = M_F^-1 G_F^T nu, S nu = b with S = G_F M_F^-1 G_F^T. Throws common::InputError if
// G_F has dependent rows, naming the joint of the first dependent row. Sparse (no dense work
// that grows with the model) unless S looks singular.
Eigen::VectorXd MinNormCorrection(const DescriptorModel& model, const SparseMatrix& g_sparse,
                                  const Eigen::VectorXd& minv, const std::vector<int>& free,
                                  const Eigen::VectorXd& b, const char* context) {
  Eigen::VectorXd minv_f(free.size());
  for (size_t j = 0; j < free.size(); ++j) minv_f[j] = minv[free[j]];
  {
    const SparseMatrix gf = SparseColumns(g_sparse, free);
    Eigen::VectorXd nu;
    if (SparseSchurSolve(gf, minv_f, b, &nu)) return minv_f.asDiagonal() * (gf.transpose() * nu);
  }
  const Eigen::MatrixXd gf = Columns(Eigen::MatrixXd(g_sparse), free);
  // Rank check on G_F^T M_F^-1/2 (columns = constraint rows): column-pivoted QR names the rows
  // that depend on the others.
  const Eigen::MatrixXd scaled = (minv_f.cwiseSqrt().asDiagonal() * gf.transpose());
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(scaled);
  qr.setThreshold(1e-10);
  if (qr.rank() < gf.rows()) {
    const int row = qr.colsPermutation().indices()[qr.rank()];
    throw common::InputError(kWhere, JointOfRow(model, row) + " cannot be satisfied " + context +
                                 ": its constraint rows depend on the others (Phi_q has rank " +
                                 std::to_string(qr.rank()) + " < " + std::to_string(gf.rows()) +
                                 " on the free coordinates)");
  }
  const Eigen::MatrixXd s = gf * minv_f.asDiagonal() * gf.transpose();
  const Eigen::VectorXd nu = s.ldlt().solve(b);
  return minv_f.asDiagonal() * (gf.transpose() * nu);
}

// Name of the body owning coordinate i, plus the coordinate name.
std::string BodyOfCoordinate(const DescriptorModel& model, int i, bool velocity) {
  const auto names = velocity ? model.velocity_names() : model.coordinate_names();
  return "body '" + model.body(i / 3).name + "' (" + names[i] + ")";
}

}  // namespace

std::string JointOfRow(const DescriptorModel& model, int row) {
  for (int k = model.num_constraints() - 1; k >= 0; --k)
    if (row >= model.constraint_offset(k)) return "joint '" + model.constraint(k).name() + "'";
  return "constraint row " + std::to_string(row);
}

void SolveAugmentedSystem(const DescriptorModel& model, const Eigen::VectorXd& q,
                          const Eigen::VectorXd& v, const Eigen::VectorXd& u, ModelData* data,
                          Eigen::VectorXd* a, Eigen::VectorXd* lambda) {
  const int nl = model.nlambda();
  const Eigen::VectorXd minv = model.mass_diagonal().cwiseInverse();
  model.CalcDerivatives(q, v, Eigen::VectorXd::Zero(nl), u, data);
  if (nl == 0) {
    *lambda = Eigen::VectorXd();
    *a = minv.cwiseProduct(data->f);
    return;
  }
  // S lambda = -(Phi_q v)_q v - G M^-1 f,  a = M^-1 (f + G^T lambda).
  const Eigen::VectorXd rhs =
      -(data->phi_q_v_q * v) - data->phi_q * minv.cwiseProduct(data->f);
  if (SparseSchurSolve(data->phi_q, minv, rhs, lambda)) {
    *a = minv.cwiseProduct(data->f + data->phi_q.transpose() * *lambda);
    return;
  }
  // S looks singular: the dense rank-revealing path names the joint (or solves, if it is not).
  const Eigen::MatrixXd g(data->phi_q);
  // Same rank check as for the projections (the model checked full rank only at its q0).
  const Eigen::MatrixXd scaled = minv.cwiseSqrt().asDiagonal() * g.transpose();
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(scaled);
  qr.setThreshold(1e-10);
  if (qr.rank() < nl) {
    const int row = qr.colsPermutation().indices()[qr.rank()];
    throw common::InputError(kWhere, JointOfRow(model, row) +
                                 ": the constraint Jacobian loses full row rank here (rank " +
                                 std::to_string(qr.rank()) + " < " + std::to_string(nl) +
                                 "), so the multipliers are not determined");
  }
  const Eigen::MatrixXd s = g * minv.asDiagonal() * g.transpose();
  *lambda = s.ldlt().solve(rhs);
  *a = minv.cwiseProduct(data->f + g.transpose() * *lambda);
}

namespace {

// 1. Positions: q0 projected onto Phi = 0, changing only the free coordinates. e = q - q0 on the
// free set; each step solves G_F d = G_F e - Phi for the total correction d of minimal M-norm,
// with a backtracking safeguard on |Phi|. Throws common::InputError when it cannot.
Eigen::VectorXd ProjectPositions(const DescriptorModel& model, const Eigen::VectorXd& q0,
                                 const Eigen::VectorXd& v0, const Eigen::VectorXd& u,
                                 const std::vector<int>& free_q, const Eigen::VectorXd& minv,
                                 const ConsistencyOptions& options, ModelData* data_ptr) {
  ModelData& data = *data_ptr;
  const int nq = model.nq();
  const Eigen::VectorXd zero_l = Eigen::VectorXd::Zero(model.nlambda());
  Eigen::VectorXd q = q0;
  const double tol = options.position_tolerance * std::max(1.0, q0.lpNorm<Eigen::Infinity>());
  model.CalcDerivatives(q, v0, zero_l, u, &data);
  double res = data.phi.lpNorm<Eigen::Infinity>();
  int it = 0;
  // Phi converges quadratically, the stationarity (the tangential part of the step) linearly:
  // iterate until both the residual and the step are small. Once feasible, full steps are
  // taken (they move along the manifold, |Phi| grows only to second order and is restored by
  // the next step); before, backtracking on |Phi|.
  const double step_tol = 1e-12 * std::max(1.0, q0.lpNorm<Eigen::Infinity>());
  Eigen::VectorXd feasible;  // last iterate with |Phi| <= tol
  if (res <= tol) feasible = q;
  for (; it < options.max_iterations; ++it) {
    Eigen::VectorXd e_full = Eigen::VectorXd::Zero(nq), e(free_q.size());
    for (size_t j = 0; j < free_q.size(); ++j) {
      e[j] = q[free_q[j]] - q0[free_q[j]];
      e_full[free_q[j]] = e[j];
    }
    const Eigen::VectorXd b = data.phi_q * e_full - data.phi;  // G_F e - Phi
    const Eigen::VectorXd step =
        MinNormCorrection(model, data.phi_q, minv, free_q, b, "with the held coordinates") - e;
    if (res <= tol && step.lpNorm<Eigen::Infinity>() <= step_tol) break;
    double alpha = 1.0;
    Eigen::VectorXd trial = q;
    for (int half = 0; half < 30; ++half, alpha *= 0.5) {
      trial = q;
      for (size_t j = 0; j < free_q.size(); ++j) trial[free_q[j]] += alpha * step[j];
      model.Calc(trial, v0, u, &data);
      if (!data.phi.allFinite()) continue;
      if (res <= tol || data.phi.lpNorm<Eigen::Infinity>() < res) break;
    }
    q = trial;
    model.CalcDerivatives(q, v0, zero_l, u, &data);
    const double new_res = data.phi.lpNorm<Eigen::Infinity>();
    if (res > tol && !(new_res < res)) {  // no progress, not even with a tiny step
      res = new_res;
      ++it;
      break;
    }
    res = new_res;
    if (res <= tol) feasible = q;
  }
  if (res > tol && feasible.size() > 0) {  // stopped by the iteration limit after a tangential step
    q = feasible;
    model.CalcDerivatives(q, v0, zero_l, u, &data);
    res = data.phi.lpNorm<Eigen::Infinity>();
  }
  if (!(res <= tol)) {
    int row = 0;
    data.phi.cwiseAbs().maxCoeff(&row);
    throw common::InputError(kWhere, "cannot satisfy " + JointOfRow(model, row) + " (|Phi| = " +
                                 Format(res) + " after " + std::to_string(it) + " iterations)");
  }
  return q;
}

// 2. Velocities: one linear projection of v0 onto Phi_q v = 0 at q, changing only the free
// velocities. Throws common::InputError when the change exceeds max_correction.
Eigen::VectorXd ProjectVelocities(const DescriptorModel& model, const Eigen::VectorXd& q,
                                  const Eigen::VectorXd& v0, const Eigen::VectorXd& u,
                                  const std::vector<int>& free_v, const Eigen::VectorXd& minv,
                                  const ConsistencyOptions& options, ModelData* data) {
  Eigen::VectorXd v = v0;
  model.CalcDerivatives(q, v0, Eigen::VectorXd::Zero(model.nlambda()), u, data);
  const Eigen::VectorXd d = MinNormCorrection(model, data->phi_q, minv, free_v,
                                              -(data->phi_q * v0), "with the held velocities");
  for (size_t j = 0; j < free_v.size(); ++j) v[free_v[j]] += d[j];
  int i = 0;
  const double change = (v - v0).cwiseAbs().maxCoeff(&i);
  if (change > options.max_correction)
    throw common::InputError(kWhere,
                     BodyOfCoordinate(model, i, true) + " must change its velocity by " +
                         Format(change) + " to satisfy the velocity constraints (more than " +
                         Format(options.max_correction) + "): the initial state is inconsistent");
  return v;
}

}  // namespace

ConsistentState ProjectToConsistentState(const DescriptorModel& model, double t,
                                         const Eigen::VectorXd& q0, const Eigen::VectorXd& v0,
                                         const Eigen::VectorXd& u, const std::vector<int>& held_q,
                                         const std::vector<int>& held_v,
                                         const ConsistencyOptions& options) {
  const int nq = model.nq(), nl = model.nlambda();
  if (q0.size() != nq || v0.size() != nq)
    throw common::InputError(kWhere, "q and v must have " + std::to_string(nq) + " entries (got " +
                                 std::to_string(q0.size()) + " and " + std::to_string(v0.size()) +
                                 ")");
  if (u.size() != model.nu())
    throw common::InputError(kWhere, "the control must have " + std::to_string(model.nu()) +
                                 " entries (got " + std::to_string(u.size()) + ")");
  if (!q0.allFinite() || !v0.allFinite()) throw common::InputError(kWhere, "q or v is not finite");
  ModelData data = model.CreateData();
  const Eigen::VectorXd minv = model.mass_diagonal().cwiseInverse();
  const std::vector<int> free_q = FreeIndices(nq, held_q, "coordinate");
  const std::vector<int> free_v = FreeIndices(nq, held_v, "velocity");

  ConsistentState x;
  x.t = t;
  x.q = nl > 0 ? ProjectPositions(model, q0, v0, u, free_q, minv, options, &data) : q0;
  {
    int i = 0;
    const double move = (x.q - q0).cwiseAbs().maxCoeff(&i);
    if (move > options.max_correction)
      throw common::InputError(kWhere, BodyOfCoordinate(model, i, false) + " must move by " + Format(move) +
                                   " to satisfy the constraints (more than " +
                                   Format(options.max_correction) +
                                   "): the initial state is inconsistent");
  }
  x.v = nl > 0 ? ProjectVelocities(model, x.q, v0, u, free_v, minv, options, &data) : v0;

  // 3. Accelerations and multipliers.
  SolveAugmentedSystem(model, x.q, x.v, u, &data, &x.a, &x.lambda);
  return x;
}

}  // namespace dae
