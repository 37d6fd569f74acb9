// The Radau IIA collocation NLP of a CollocationFunctions problem for IPOPT (full Newton:
// exact first and second derivatives by the nested dual numbers of dual.h).
//
// Time is scaled to tau in [0, 1], t = T tau, so a free final time T is one more unknown. The
// mesh 0 = tau_0 < ... < tau_N = 1 has intervals of length dtau_i; in interval i the state is
// the collocation polynomial through X_i0 (= the previous interval's end) and the stage states
// X_i1..X_i3 (X_i3 at the interval's end), the control a variable U_ik at each collocation point.
//
// Unknowns: X(m), m = 3 i + j (m = 0 is x0, fixed by its bounds); U(q), q = 3 i + k - 1; the
// spring stiffness k (fixed unless free); T (fixed unless free).
// Constraints, in this order:
//   defects   X_ij - X_i0 - T dtau_i sum_k A_jk f(y_ik) = 0          (3 N nx rows)
//   terminal  X(3N) - terminal_state = 0                              (nx rows, if set)
//   path      |force|(y_ik) <= force_bound at every collocation point (3 N rows, if set; not
//             at t = 0, which is no collocation point: there the state is x0 and a row on the
//             extrapolated control would nearly repeat interval 0's rows, a degenerate set)
// Objective: tf_weight T + h(X(3N)) + sum_ik T dtau_i b_k Running(y_ik) (Radau quadrature).
// y_ik = [X(3i+k), U(3i+k-1), k] is the local vector of point (i, k).
//
// Derivatives are assembled from local dense blocks in y (and T, which every term holds
// linearly); entries may repeat in the sparsity lists (IPOPT sums duplicates). The structure and
// the values come from the same loops, so they cannot disagree.
#pragma once

#include <IpTNLP.hpp>

#include <array>
#include <cmath>
#include <vector>

#include "problems/reference/dual.h"
#include "problems/reference/radau_iia.h"

namespace problems {

// IPOPT's answer, kept by finalize_solution.
struct RadauNlpSolution {
  Ipopt::SolverReturn status = Ipopt::UNASSIGNED;
  std::vector<double> x, lambda, z_lower, z_upper;
  double objective = 0.0;
};

template <class F>
class RadauNlp : public Ipopt::TNLP {
 public:
  static constexpr int NX = F::kNx, NU = F::kNu, L = F::kLocal, S = radau::kStages;
  using D1 = Dual<double, L>;
  using D2 = Dual<Dual<double, L>, L>;

  // mesh: tau_0 = 0 < ... < tau_N = 1; start: a full vector of unknowns (num_variables()).
  RadauNlp(const F& f, std::vector<double> mesh, std::vector<double> start)
      : f_(f), mesh_(std::move(mesh)), start_(std::move(start)) {
    N_ = static_cast<int>(mesh_.size()) - 1;
    const CollocationCase& c = f_.data();
    has_terminal_ = c.terminal_state.size() == NX;
    has_path_ = c.has_force_bound();
  }

  void set_start(std::vector<double> start) { start_ = std::move(start); }
  int intervals() const { return N_; }
  int num_variables() const { return NX * (S * N_ + 1) + NU * S * N_ + 2; }
  int XIndex(int m) const { return NX * m; }
  int UIndex(int q) const { return NX * (S * N_ + 1) + NU * q; }
  int KIndex() const { return NX * (S * N_ + 1) + NU * S * N_; }
  int TIndex() const { return KIndex() + 1; }
  int DefectRow(int i, int j) const { return NX * (S * i + j - 1); }  // j = 1..3
  int TerminalRow() const { return NX * S * N_; }
  int PathRow() const { return TerminalRow() + (has_terminal_ ? NX : 0); }
  int num_constraints() const { return PathRow() + (has_path_ ? S * N_ : 0); }
  const F& functions() const { return f_; }
  const std::vector<double>& mesh() const { return mesh_; }
  const RadauNlpSolution& solution() const { return solution_; }

  // y of collocation point (i, k), k = 1..3, from the unknowns v.
  template <class T>
  void LoadPoint(const double* v, int i, int k, T* y) const {
    const int xs = XIndex(S * i + k), us = UIndex(S * i + k - 1);
    for (int a = 0; a < NX; ++a) y[a] = T(v[xs + a]);
    for (int a = 0; a < NU; ++a) y[NX + a] = T(v[us + a]);
    y[L - 1] = T(v[KIndex()]);
  }

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac,
                    Ipopt::Index& nnz_h, IndexStyleEnum& style) override {
    n = num_variables();
    m = num_constraints();
    nnz_jac = 0;
    JacobianPass(nullptr, [&](int, int, double) { ++nnz_jac; });
    nnz_h = 0;
    HessianPass(nullptr, 0.0, nullptr, [&](int, int, double) { ++nnz_h; });
    style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Ipopt::Index n, Ipopt::Number* xl, Ipopt::Number* xu, Ipopt::Index m,
                       Ipopt::Number* gl, Ipopt::Number* gu) override {
    const CollocationCase& c = f_.data();
    const double inf = 2e19;
    for (int i = 0; i < n; ++i) xl[i] = -inf, xu[i] = inf;
    for (int a = 0; a < NX; ++a) xl[a] = xu[a] = c.x0[a];
    if (std::isfinite(c.control_bound))
      for (int q = 0; q < S * N_; ++q)
        for (int a = 0; a < NU; ++a)
          xl[UIndex(q) + a] = -c.control_bound, xu[UIndex(q) + a] = c.control_bound;
    xl[KIndex()] = c.free_k ? c.k_lower : c.spring_k;
    xu[KIndex()] = c.free_k ? c.k_upper : c.spring_k;
    xl[TIndex()] = c.free_tf ? c.tf_lower : c.tf;
    xu[TIndex()] = c.free_tf ? c.tf_upper : c.tf;
    for (int r = 0; r < m; ++r) gl[r] = gu[r] = 0.0;
    if (has_terminal_)
      for (int a = 0; a < NX; ++a) gl[TerminalRow() + a] = gu[TerminalRow() + a] = c.terminal_state[a];
    if (has_path_)
      for (int r = PathRow(); r < m; ++r) gl[r] = -inf, gu[r] = c.force_bound;
    return true;
  }

  bool get_starting_point(Ipopt::Index n, bool init_x, Ipopt::Number* x, bool init_z,
                          Ipopt::Number*, Ipopt::Number*, Ipopt::Index, bool init_lambda,
                          Ipopt::Number*) override {
    if (init_z || init_lambda) return false;
    for (int i = 0; i < n; ++i) x[i] = start_[i];
    return true;
  }

  bool eval_f(Ipopt::Index, const Ipopt::Number* v, bool, Ipopt::Number& obj) override {
    const radau::Tableau& tab = radau::Coefficients();
    const double T = v[TIndex()];
    double y[L];
    LoadEnd(v, y);
    obj = f_.data().tf_weight * T + f_.Terminal(y);
    for (int i = 0; i < N_; ++i)
      for (int k = 1; k <= S; ++k) {
        LoadPoint(v, i, k, y);
        obj += T * Dtau(i) * tab.b[k - 1] * f_.Running(y);
      }
    return true;
  }

  bool eval_grad_f(Ipopt::Index n, const Ipopt::Number* v, bool, Ipopt::Number* grad) override {
    const radau::Tableau& tab = radau::Coefficients();
    const double T = v[TIndex()];
    for (int i = 0; i < n; ++i) grad[i] = 0.0;
    D1 y[L];
    LoadEnd(v, y);
    Seed(y);
    const D1 h = f_.Terminal(y);
    for (int a = 0; a < NX; ++a) grad[XIndex(S * N_) + a] += h.d[a];
    grad[TIndex()] += f_.data().tf_weight;
    for (int i = 0; i < N_; ++i)
      for (int k = 1; k <= S; ++k) {
        LoadPoint(v, i, k, y);
        Seed(y);
        const D1 r = f_.Running(y);
        const double w = Dtau(i) * tab.b[k - 1];
        for (int a = 0; a < L; ++a) grad[PointColumn(i, k, a)] += T * w * r.d[a];
        grad[TIndex()] += w * r.v;
      }
    return true;
  }

  bool eval_g(Ipopt::Index, const Ipopt::Number* v, bool, Ipopt::Index, Ipopt::Number* g) override {
    const radau::Tableau& tab = radau::Coefficients();
    const double T = v[TIndex()];
    for (int i = 0; i < N_; ++i) {
      double fk[S][NX];
      double y[L];
      for (int k = 1; k <= S; ++k) {
        LoadPoint(v, i, k, y);
        f_.Dynamics(y, fk[k - 1]);
      }
      for (int j = 1; j <= S; ++j)
        for (int a = 0; a < NX; ++a) {
          double s = 0.0;
          for (int k = 0; k < S; ++k) s += tab.A[j - 1][k] * fk[k][a];
          g[DefectRow(i, j) + a] =
              v[XIndex(S * i + j) + a] - v[XIndex(S * i) + a] - T * Dtau(i) * s;
        }
    }
    if (has_terminal_)
      for (int a = 0; a < NX; ++a) g[TerminalRow() + a] = v[XIndex(S * N_) + a];
    if (has_path_) {
      double y[L];
      for (int i = 0; i < N_; ++i)
        for (int k = 1; k <= S; ++k) {
          LoadPoint(v, i, k, y);
          g[PathRow() + S * i + k - 1] = f_.Force(y);
        }
    }
    return true;
  }

  bool eval_jac_g(Ipopt::Index, const Ipopt::Number* v, bool, Ipopt::Index, Ipopt::Index,
                  Ipopt::Index* rows, Ipopt::Index* cols, Ipopt::Number* values) override {
    int e = 0;
    if (values == nullptr) {
      JacobianPass(nullptr, [&](int r, int c, double) { rows[e] = r, cols[e] = c, ++e; });
    } else {
      JacobianPass(v, [&](int, int, double val) { values[e++] = val; });
    }
    return true;
  }

  bool eval_h(Ipopt::Index, const Ipopt::Number* v, bool, Ipopt::Number sigma, Ipopt::Index,
              const Ipopt::Number* lambda, bool, Ipopt::Index, Ipopt::Index* rows,
              Ipopt::Index* cols, Ipopt::Number* values) override {
    int e = 0;
    if (values == nullptr) {
      HessianPass(nullptr, 0.0, nullptr, [&](int r, int c, double) { rows[e] = r, cols[e] = c, ++e; });
    } else {
      HessianPass(v, sigma, lambda, [&](int, int, double val) { values[e++] = val; });
    }
    return true;
  }

  void finalize_solution(Ipopt::SolverReturn status, Ipopt::Index n, const Ipopt::Number* x,
                         const Ipopt::Number* z_L, const Ipopt::Number* z_U, Ipopt::Index m,
                         const Ipopt::Number*, const Ipopt::Number* lambda, Ipopt::Number obj,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    solution_.status = status;
    solution_.x.assign(x, x + n);
    solution_.z_lower.assign(z_L, z_L + n);
    solution_.z_upper.assign(z_U, z_U + n);
    solution_.lambda.assign(lambda, lambda + m);
    solution_.objective = obj;
  }

 private:
  double Dtau(int i) const { return mesh_[i + 1] - mesh_[i]; }

  template <class T>
  static void Seed(T* y) {
    for (int a = 0; a < L; ++a) y[a] = T::Variable(y[a].v, a);
  }
  static void Seed(D2* y) {
    for (int a = 0; a < L; ++a) {
      const double c = y[a].v.v;
      y[a] = D2::Variable(Dual<double, L>::Variable(c, a), a);
    }
  }
  // y at tf: the last state, zero control (the terminal functions read x only).
  template <class T>
  void LoadEnd(const double* v, T* y) const {
    for (int a = 0; a < NX; ++a) y[a] = T(v[XIndex(S * N_) + a]);
    for (int a = 0; a < NU; ++a) y[NX + a] = T(0.0);
    y[L - 1] = T(v[KIndex()]);
  }
  // The unknown that entry a of y_ik is.
  int PointColumn(int i, int k, int a) const {
    if (a < NX) return XIndex(S * i + k) + a;
    if (a < NX + NU) return UIndex(S * i + k - 1) + a - NX;
    return KIndex();
  }
  // Calls emit(row, col, value) for every Jacobian entry, in a fixed order; v == nullptr: the
  // structure only (values 0).
  template <class Emit>
  void JacobianPass(const double* v, Emit emit) const {
    const radau::Tableau& tab = radau::Coefficients();
    for (int i = 0; i < N_; ++i) {
      D1 fk[S][NX];
      if (v) {
        D1 y[L];
        for (int k = 1; k <= S; ++k) {
          LoadPoint(v, i, k, y);
          Seed(y);
          f_.Dynamics(y, fk[k - 1]);
        }
      }
      const double T = v ? v[TIndex()] : 0.0;
      for (int j = 1; j <= S; ++j)
        for (int a = 0; a < NX; ++a) {
          const int row = DefectRow(i, j) + a;
          emit(row, XIndex(S * i + j) + a, 1.0);
          emit(row, XIndex(S * i) + a, -1.0);
          double dT = 0.0;
          for (int k = 1; k <= S; ++k) {
            const double w = T * Dtau(i) * tab.A[j - 1][k - 1];
            for (int b = 0; b < L; ++b) emit(row, PointColumn(i, k, b), v ? -w * fk[k - 1][a].d[b] : 0.0);
            if (v) dT -= Dtau(i) * tab.A[j - 1][k - 1] * fk[k - 1][a].v;
          }
          emit(row, TIndex(), dT);
        }
    }
    if (has_terminal_)
      for (int a = 0; a < NX; ++a) emit(TerminalRow() + a, XIndex(S * N_) + a, 1.0);
    if (has_path_) PathJacobian(v, emit);
  }

  template <class Emit>
  void PathJacobian(const double* v, Emit emit) const {
    D1 y[L];
    D1 g;
    for (int i = 0; i < N_; ++i)
      for (int k = 1; k <= S; ++k) {
        if (v) {
          LoadPoint(v, i, k, y);
          Seed(y);
          g = f_.Force(y);
        }
        for (int a = 0; a < L; ++a)
          emit(PathRow() + S * i + k - 1, PointColumn(i, k, a), v ? g.d[a] : 0.0);
      }
  }

  // Lower triangle of the Lagrangian's Hessian, emit(row, col, value) in a fixed order.
  template <class Emit>
  void HessianPass(const double* v, double sigma, const double* lambda, Emit emit) const {
    const radau::Tableau& tab = radau::Coefficients();
    const double T = v ? v[TIndex()] : 0.0;
    auto lower = [&](int r, int c, double val) {
      if (r >= c) emit(r, c, val);
    };
    // Terminal penalty in X(3N) (and nothing else).
    {
      D2 y[L], h;
      if (v) {
        LoadEnd(v, y);
        Seed(y);
        h = f_.Terminal(y);
      }
      for (int a = 0; a < NX; ++a)
        for (int b = 0; b <= a; ++b)
          emit(XIndex(S * N_) + a, XIndex(S * N_) + b, v ? sigma * h.d[a].d[b] : 0.0);
    }
    for (int i = 0; i < N_; ++i)
      for (int k = 1; k <= S; ++k) {
        // Q = dtau (sigma b_k Running - w.f), w = sum_j lambda_ij A_jk; the point's Hessian
        // block is T Q_yy + mu g_yy, its T row Q_y.
        D2 y[L], Q, G;
        if (v) {
          LoadPoint(v, i, k, y);
          Seed(y);
          D2 f[NX];
          f_.Dynamics(y, f);
          Q = (sigma * tab.b[k - 1]) * f_.Running(y);
          for (int a = 0; a < NX; ++a) {
            double w = 0.0;
            for (int j = 1; j <= S; ++j) w += lambda[DefectRow(i, j) + a] * tab.A[j - 1][k - 1];
            Q -= w * f[a];
          }
          Q = Dtau(i) * Q;
          if (has_path_) G = lambda[PathRow() + S * i + k - 1] * f_.Force(y);
        }
        for (int a = 0; a < L; ++a)
          for (int b = 0; b < L; ++b)
            lower(PointColumn(i, k, a), PointColumn(i, k, b),
                  v ? T * Q.d[a].d[b] + (has_path_ ? G.d[a].d[b] : 0.0) : 0.0);
        for (int a = 0; a < L; ++a) emit(TIndex(), PointColumn(i, k, a), v ? Q.d[a].v : 0.0);
      }
  }

  F f_;
  std::vector<double> mesh_;
  std::vector<double> start_;
  int N_ = 0;
  bool has_terminal_ = false, has_path_ = false;
  RadauNlpSolution solution_;
};

}  // namespace problems
