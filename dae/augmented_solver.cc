#include "dae/augmented_solver.h"

#include <algorithm>
#include <cmath>

namespace dae {
namespace {

// Pivots below this fraction of the largest: S singular (Phi_q rank deficient).
constexpr double kPivotRatio = 1e-14;

}  // namespace

AugmentedSolver::AugmentedSolver(const DescriptorModel& model)
    : model_(model), data_(model.CreateData()) {
  const int nq = model.nq(), nl = model.nlambda();
  minv_ = model.mass_diagonal().cwiseInverse();
  zero_lambda_ = Eigen::VectorXd::Zero(nl);
  rhs_.resize(nl);
  nu_.resize(nl);
  work_.resize(nq);
  // Pattern of S: every pair of rows sharing a coordinate (a column of G).
  const SparseMatrix& g = data_.phi_q;
  std::vector<Eigen::Triplet<double, int>> pairs;
  for (int k = 0; k < g.outerSize(); ++k)
    for (int a = g.outerIndexPtr()[k]; a < g.outerIndexPtr()[k + 1]; ++a)
      for (int b = g.outerIndexPtr()[k]; b < g.outerIndexPtr()[k + 1]; ++b)
        pairs.emplace_back(g.innerIndexPtr()[a], g.innerIndexPtr()[b], 1.0);
  s_.resize(nl, nl);
  s_.setFromTriplets(pairs.begin(), pairs.end());
  s_.makeCompressed();
  for (int k = 0; k < g.outerSize(); ++k)
    for (int a = g.outerIndexPtr()[k]; a < g.outerIndexPtr()[k + 1]; ++a)
      for (int b = g.outerIndexPtr()[k]; b < g.outerIndexPtr()[k + 1]; ++b) {
        const int row = g.innerIndexPtr()[a], col = g.innerIndexPtr()[b];
        const int* begin = s_.innerIndexPtr() + s_.outerIndexPtr()[col];
        const int* end = s_.innerIndexPtr() + s_.outerIndexPtr()[col + 1];
        const int dest = static_cast<int>(std::lower_bound(begin, end, row) - s_.innerIndexPtr());
        products_.push_back({dest, a, b, k});
      }
  if (nl > 0) ldlt_.analyzePattern(s_);
}

bool AugmentedSolver::Evaluate(const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                               const Eigen::VectorXd& u, bool refactor) {
  model_.CalcDerivatives(q, v, zero_lambda_, u, &data_);
  if (!refactor || model_.nlambda() == 0) return true;
  double* s = s_.valuePtr();
  std::fill(s, s + s_.nonZeros(), 0.0);
  const double* g = data_.phi_q.valuePtr();
  for (const Product& p : products_) s[p.dest] += g[p.a] * minv_[p.k] * g[p.b];
  ldlt_.factorize(s_);
  if (ldlt_.info() != Eigen::Success) return false;
  const auto& d = ldlt_.vectorD();
  return d.minCoeff() > kPivotRatio * d.cwiseAbs().maxCoeff();
}

void AugmentedSolver::CorrectionFrom(const Eigen::VectorXd& r, Eigen::VectorXd* x) {
  nu_ = ldlt_.solve(r);
  const SparseMatrix& g = data_.phi_q;
  x->resize(model_.nq());
  for (int k = 0; k < g.outerSize(); ++k) {
    double sum = 0.0;
    for (int e = g.outerIndexPtr()[k]; e < g.outerIndexPtr()[k + 1]; ++e)
      sum += g.valuePtr()[e] * nu_[g.innerIndexPtr()[e]];
    (*x)[k] = minv_[k] * sum;
  }
}

void AugmentedSolver::SolveMultipliers(const Eigen::VectorXd& v, Eigen::VectorXd* lambda,
                                       Eigen::VectorXd* a) {
  const int nq = model_.nq(), nl = model_.nlambda();
  const SparseMatrix& g = data_.phi_q;
  const SparseMatrix& gv = data_.phi_q_v_q;
  const Eigen::VectorXd& f = data_.f;
  // rhs = -(Phi_q v)_q v - G M^-1 f
  rhs_.setZero();
  for (int k = 0; k < nq; ++k) {
    for (int e = gv.outerIndexPtr()[k]; e < gv.outerIndexPtr()[k + 1]; ++e)
      rhs_[gv.innerIndexPtr()[e]] -= gv.valuePtr()[e] * v[k];
    for (int e = g.outerIndexPtr()[k]; e < g.outerIndexPtr()[k + 1]; ++e)
      rhs_[g.innerIndexPtr()[e]] -= g.valuePtr()[e] * minv_[k] * f[k];
  }
  if (nl > 0) {
    *lambda = ldlt_.solve(rhs_);
  } else {
    lambda->resize(0);
  }
  if (!a) return;
  a->resize(nq);
  for (int k = 0; k < nq; ++k) {
    double sum = f[k];
    for (int e = g.outerIndexPtr()[k]; e < g.outerIndexPtr()[k + 1]; ++e)
      sum += g.valuePtr()[e] * (*lambda)[g.innerIndexPtr()[e]];
    (*a)[k] = minv_[k] * sum;
  }
}

bool AugmentedSolver::Solve(const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                            const Eigen::VectorXd& u, Eigen::VectorXd* lambda,
                            Eigen::VectorXd* a) {
  if (!Evaluate(q, v, u, true)) return false;
  SolveMultipliers(v, lambda, a);
  return lambda->allFinite();
}

bool AugmentedSolver::Project(double tolerance, int max_iterations, const Eigen::VectorXd& u,
                              Eigen::VectorXd* q, Eigen::VectorXd* v, Eigen::VectorXd* lambda,
                              Eigen::VectorXd* a) {
  const int nl = model_.nlambda();
  if (nl == 0) return Solve(*q, *v, u, lambda, a);
  bool feasible = false;
  for (int it = 0; it <= max_iterations; ++it) {
    if (!Evaluate(*q, *v, u, true)) return false;
    if (data_.phi.lpNorm<Eigen::Infinity>() <= tolerance) {
      feasible = true;
      break;
    }
    if (it == max_iterations) break;
    CorrectionFrom(data_.phi, &work_);
    *q -= work_;
  }
  if (!feasible) return false;
  // Velocities: the M-weighted projection onto G v = 0 (S is factorized at the final q).
  rhs_ = data_.phi_q * *v;
  CorrectionFrom(rhs_, &work_);
  *v -= work_;
  // (Phi_q v)_q at the new v; G and S are unchanged.
  if (!Evaluate(*q, *v, u, false)) return false;
  SolveMultipliers(*v, lambda, a);
  return lambda->allFinite() && q->allFinite() && v->allFinite();
}

}  // namespace dae
