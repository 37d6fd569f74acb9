// Direct collocation of a minimal-coordinate optimal control problem as an IPOPT TNLP.
//
// Model (a struct like PendulumModel): state x = (q, v) of size nx = 2 nq, control u of size nu,
//   x' = f(x, u) = (v, a(x, u)),  J = h(x(tf)) + 1/2 int_0^tf r(x, u) dt,  x(0) fixed.
// Control: piecewise constant on N equal intervals [t_k, t_k+1], step dt = tf / N.
// State: separated Hermite-Simpson on each interval, with the interval's u_k at all three points
// (the control is smooth inside an interval, so the scheme keeps its fourth order there):
//   c_m = x_m - (x_k + x_k+1) / 2 - dt/8 (f(x_k, u_k) - f(x_k+1, u_k))                 = 0
//   c_e = x_k+1 - x_k - dt/6 (f(x_k, u_k) + 4 f(x_m, u_k) + f(x_k+1, u_k))             = 0
// Running cost by the matching Simpson rule: dt/6 (r(x_k, u_k) + 4 r(x_m, u_k) + r(x_k+1, u_k)).
//
// Variables z = [x_0, (u_0, x_m0, x_1), (u_1, x_m1, x_2), ..., (u_N-1, x_mN-1, x_N)],
// x_0 fixed by equal bounds (IPOPT removes it). Constraints per interval: [c_m; c_e].
// The constraint Jacobian is sparse with the structural pattern of f (the first nq rows of f are
// v, linear); the Hessian of the Lagrangian is exact: every nonlinear term is a function of one
// collocation point (x_p, u_k), differentiated twice by second-order dual numbers.
#ifndef DMOC_BENCH_BASELINES_HERMITE_SIMPSON_NLP_H_
#define DMOC_BENCH_BASELINES_HERMITE_SIMPSON_NLP_H_

#include <IpTNLP.hpp>

#include <algorithm>
#include <map>
#include <utility>
#include <vector>

#include "bench/baselines/dual.h"
#include "bench/baselines/second_order_dual.h"

namespace baselines {

template <class Model>
class HermiteSimpsonNlp : public Ipopt::TNLP {
 public:
  static constexpr int nq = Model::nq;
  static constexpr int nx = Model::nx;
  static constexpr int nu = Model::nu;
  static constexpr int nz = nx + nu;  // one collocation point: (x_p, u_k)
  static constexpr int kStride = nu + 2 * nx;

  explicit HermiteSimpsonNlp(int intervals)
      : intervals_(intervals), dt_(Model::kTf / intervals) {
    BuildJacobianPattern();
    BuildHessianPattern();
    BuildInitialGuess();
  }

  int intervals() const { return intervals_; }
  int num_variables() const { return intervals_ * kStride + nx; }
  int num_constraints() const { return 2 * nx * intervals_; }

  // Index of the first component of x_k, u_k and the midpoint state of interval k.
  int StateIndex(int k) const { return k * kStride; }
  int ControlIndex(int k) const { return k * kStride + nx; }
  int MidpointIndex(int k) const { return k * kStride + nx + nu; }

  // Results of the last solve.
  const std::vector<double>& solution() const { return solution_; }
  double objective() const { return objective_; }
  Ipopt::SolverReturn status() const { return status_; }

  // The NLP objective at z (the discrete J).
  double Objective(const double* z) const {
    double sum = 0.0;
    for (int k = 0; k < intervals_; ++k) {
      const double* u = z + ControlIndex(k);
      sum += PointCost(z + StateIndex(k), u) + 4.0 * PointCost(z + MidpointIndex(k), u) +
             PointCost(z + StateIndex(k + 1), u);
    }
    return Model::TerminalCost(z + StateIndex(intervals_)) + 0.5 * dt_ / 6.0 * sum;
  }

  // ---- Ipopt::TNLP ----
  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac_g,
                    Ipopt::Index& nnz_h_lag, IndexStyleEnum& index_style) override {
    n = num_variables();
    m = num_constraints();
    nnz_jac_g = static_cast<Ipopt::Index>(jac_rows_.size());
    nnz_h_lag = static_cast<Ipopt::Index>(hess_rows_.size());
    index_style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Ipopt::Index n, double* z_l, double* z_u, Ipopt::Index m, double* g_l,
                       double* g_u) override {
    std::fill(z_l, z_l + n, -1e20);
    std::fill(z_u, z_u + n, 1e20);
    double x0[nx];
    Model::InitialState(x0);
    for (int i = 0; i < nx; ++i) z_l[i] = z_u[i] = x0[i];
    std::fill(g_l, g_l + m, 0.0);
    std::fill(g_u, g_u + m, 0.0);
    return true;
  }

  bool get_starting_point(Ipopt::Index n, bool init_z, double* z, bool init_bound_mult,
                          double* z_l, double* z_u, Ipopt::Index m, bool init_lambda,
                          double* lambda) override {
    if (!init_z || init_bound_mult || init_lambda) return false;
    std::copy(initial_guess_.begin(), initial_guess_.end(), z);
    return true;
  }

  bool eval_f(Ipopt::Index n, const double* z, bool new_z, double& obj) override {
    obj = Objective(z);
    return true;
  }

  bool eval_grad_f(Ipopt::Index n, const double* z, bool new_z, double* grad) override {
    std::fill(grad, grad + n, 0.0);
    const double w = 0.5 * dt_ / 6.0;
    for (int k = 0; k < intervals_; ++k) {
      AddPointCostGradient(z, StateIndex(k), k, w, grad);
      AddPointCostGradient(z, MidpointIndex(k), k, 4.0 * w, grad);
      AddPointCostGradient(z, StateIndex(k + 1), k, w, grad);
    }
    using D = Dual<double, nx>;
    D x[nx];
    const int base = StateIndex(intervals_);
    for (int i = 0; i < nx; ++i) x[i] = Seed1<nx>(z[base + i], i);
    const D h = Model::TerminalCost(x);
    for (int i = 0; i < nx; ++i) grad[base + i] += h.da[i];
    return true;
  }

  bool eval_g(Ipopt::Index n, const double* z, bool new_z, Ipopt::Index m, double* g) override {
    for (int k = 0; k < intervals_; ++k) {
      const double* u = z + ControlIndex(k);
      const double* xk = z + StateIndex(k);
      const double* xm = z + MidpointIndex(k);
      const double* xe = z + StateIndex(k + 1);
      double fk[nx], fm[nx], fe[nx];
      Rhs(xk, u, fk);
      Rhs(xm, u, fm);
      Rhs(xe, u, fe);
      double* cm = g + 2 * nx * k;
      double* ce = cm + nx;
      for (int i = 0; i < nx; ++i) {
        cm[i] = xm[i] - 0.5 * (xk[i] + xe[i]) - dt_ / 8.0 * (fk[i] - fe[i]);
        ce[i] = xe[i] - xk[i] - dt_ / 6.0 * (fk[i] + 4.0 * fm[i] + fe[i]);
      }
    }
    return true;
  }

  bool eval_jac_g(Ipopt::Index n, const double* z, bool new_z, Ipopt::Index m,
                  Ipopt::Index nele, Ipopt::Index* rows, Ipopt::Index* cols,
                  double* values) override {
    if (values == nullptr) {
      std::copy(jac_rows_.begin(), jac_rows_.end(), rows);
      std::copy(jac_cols_.begin(), jac_cols_.end(), cols);
      return true;
    }
    int e = 0;
    for (int k = 0; k < intervals_; ++k) {
      PointJacobian jk, jm, je;
      AccelerationJacobian(z + StateIndex(k), z + ControlIndex(k), &jk);
      AccelerationJacobian(z + MidpointIndex(k), z + ControlIndex(k), &jm);
      AccelerationJacobian(z + StateIndex(k + 1), z + ControlIndex(k), &je);
      WalkIntervalJacobian(k, &jk, &jm, &je, nullptr, nullptr, values, &e);
    }
    return true;
  }

  bool eval_h(Ipopt::Index n, const double* z, bool new_z, double sigma, Ipopt::Index m,
              const double* y, bool new_y, Ipopt::Index nele, Ipopt::Index* rows,
              Ipopt::Index* cols, double* values) override {
    if (values == nullptr) {
      std::copy(hess_rows_.begin(), hess_rows_.end(), rows);
      std::copy(hess_cols_.begin(), hess_cols_.end(), cols);
      return true;
    }
    std::fill(values, values + nele, 0.0);
    const double wr = sigma * 0.5 * dt_ / 6.0;
    int c = 0;  // running index into hess_slot_
    double wa[nq];
    for (int k = 0; k < intervals_; ++k) {
      const double* ym = y + 2 * nx * k;
      const double* ye = ym + nx;
      // Weights of a(x_p, u_k) in y_m . c_m + y_e . c_e (only the acceleration rows are nonlinear).
      for (int i = 0; i < nq; ++i) wa[i] = -dt_ / 8.0 * ym[nq + i] - dt_ / 6.0 * ye[nq + i];
      AddPointHessian(z + StateIndex(k), z + ControlIndex(k), wr, wa, values, &c);
      for (int i = 0; i < nq; ++i) wa[i] = -4.0 * dt_ / 6.0 * ye[nq + i];
      AddPointHessian(z + MidpointIndex(k), z + ControlIndex(k), 4.0 * wr, wa, values, &c);
      for (int i = 0; i < nq; ++i) wa[i] = dt_ / 8.0 * ym[nq + i] - dt_ / 6.0 * ye[nq + i];
      AddPointHessian(z + StateIndex(k + 1), z + ControlIndex(k), wr, wa, values, &c);
    }
    using D2 = SecondOrderDual<nx>;
    D2 x[nx];
    const int base = StateIndex(intervals_);
    for (int i = 0; i < nx; ++i) x[i] = D2::Variable(z[base + i], i);
    const D2 h = Model::TerminalCost(x);
    for (int e = 0; e < D2::kTri; ++e) values[hess_slot_[c++]] += sigma * h.h[e];
    return true;
  }

  void finalize_solution(Ipopt::SolverReturn status, Ipopt::Index n, const double* z,
                         const double* z_l, const double* z_u, Ipopt::Index m, const double* g,
                         const double* lambda, double obj, const Ipopt::IpoptData* ip_data,
                         Ipopt::IpoptCalculatedQuantities* ip_cq) override {
    status_ = status;
    objective_ = obj;
    solution_.assign(z, z + n);
  }

 private:
  // da/dx and da/du at one point (a: the nq acceleration rows of f).
  struct PointJacobian {
    double ax[nq][nx];
    double au[nq][nu];
  };

  static double PointCost(const double* x, const double* u) {
    double a[nq];
    Model::Acceleration(x, u, a);
    return Model::RunningCost(x, u, a);
  }

  static void Rhs(const double* x, const double* u, double* f) {
    for (int i = 0; i < nq; ++i) f[i] = x[nq + i];
    Model::Acceleration(x, u, f + nq);
  }

  static void AccelerationJacobian(const double* x, const double* u, PointJacobian* jac) {
    using D = Dual<double, nz>;
    D xd[nx], ud[nu], a[nq];
    for (int i = 0; i < nx; ++i) xd[i] = Seed1<nz>(x[i], i);
    for (int i = 0; i < nu; ++i) ud[i] = Seed1<nz>(u[i], nx + i);
    Model::Acceleration(xd, ud, a);
    for (int i = 0; i < nq; ++i) {
      for (int j = 0; j < nx; ++j) jac->ax[i][j] = a[i].da[j];
      for (int j = 0; j < nu; ++j) jac->au[i][j] = a[i].da[nx + j];
    }
  }

  // Structural pattern of df/dx and df/du: rows < nq are v (df_i/dv_i = 1), the rest dense.
  static bool FxNonzero(int i, int j) { return i < nq ? j == nq + i : true; }
  static bool FuNonzero(int i, int j) { return i >= nq; }
  static double Fx(const PointJacobian* p, int i, int j) {
    if (p == nullptr) return 0.0;
    return i < nq ? (j == nq + i ? 1.0 : 0.0) : p->ax[i - nq][j];
  }
  static double Fu(const PointJacobian* p, int i, int j) {
    return (p == nullptr || i < nq) ? 0.0 : p->au[i - nq][j];
  }

  // One walk over the structural nonzeros of interval k, in a fixed order: records the pattern
  // (rows/cols non-null) or the values (values non-null), so both always agree.
  void WalkIntervalJacobian(int k, const PointJacobian* jk, const PointJacobian* jm,
                            const PointJacobian* je, std::vector<int>* rows,
                            std::vector<int>* cols, double* values, int* e) const {
    const double h = dt_;
    auto emit = [&](int row, int col, double v) {
      if (rows != nullptr) {
        rows->push_back(row);
        cols->push_back(col);
      } else {
        values[(*e)++] = v;
      }
    };
    const int xk = StateIndex(k), uk = ControlIndex(k), xm = MidpointIndex(k),
              xe = StateIndex(k + 1);
    const int row_m = 2 * nx * k, row_e = row_m + nx;
    for (int i = 0; i < nx; ++i) {
      // c_m row i.
      for (int j = 0; j < nx; ++j)
        if (i == j || FxNonzero(i, j))
          emit(row_m + i, xk + j, -0.5 * (i == j) - h / 8.0 * Fx(jk, i, j));
      for (int j = 0; j < nu; ++j)
        if (FuNonzero(i, j)) emit(row_m + i, uk + j, -h / 8.0 * (Fu(jk, i, j) - Fu(je, i, j)));
      emit(row_m + i, xm + i, 1.0);
      for (int j = 0; j < nx; ++j)
        if (i == j || FxNonzero(i, j))
          emit(row_m + i, xe + j, -0.5 * (i == j) + h / 8.0 * Fx(je, i, j));
      // c_e row i.
      for (int j = 0; j < nx; ++j)
        if (i == j || FxNonzero(i, j))
          emit(row_e + i, xk + j, -1.0 * (i == j) - h / 6.0 * Fx(jk, i, j));
      for (int j = 0; j < nu; ++j)
        if (FuNonzero(i, j))
          emit(row_e + i, uk + j,
               -h / 6.0 * (Fu(jk, i, j) + 4.0 * Fu(jm, i, j) + Fu(je, i, j)));
      for (int j = 0; j < nx; ++j)
        if (FxNonzero(i, j)) emit(row_e + i, xm + j, -4.0 * h / 6.0 * Fx(jm, i, j));
      for (int j = 0; j < nx; ++j)
        if (i == j || FxNonzero(i, j))
          emit(row_e + i, xe + j, 1.0 * (i == j) - h / 6.0 * Fx(je, i, j));
    }
  }

  void BuildJacobianPattern() {
    int e = 0;
    for (int k = 0; k < intervals_; ++k)
      WalkIntervalJacobian(k, nullptr, nullptr, nullptr, &jac_rows_, &jac_cols_, nullptr, &e);
  }

  // Lower-triangle Hessian entries of one point (x at state_base, u at control_base), in the
  // order AddPointHessian adds them; duplicates across points share one slot.
  void RegisterPoint(int state_base, int control_base, std::map<std::pair<int, int>, int>* slots) {
    auto global = [&](int a) { return a < nx ? state_base + a : control_base + a - nx; };
    for (int a = 0; a < nz; ++a)
      for (int b = 0; b <= a; ++b) RegisterEntry(global(a), global(b), slots);
  }

  void RegisterEntry(int r, int c, std::map<std::pair<int, int>, int>* slots) {
    if (r < c) std::swap(r, c);
    auto it = slots->find({r, c});
    if (it == slots->end()) {
      const int s = static_cast<int>(hess_rows_.size());
      it = slots->emplace(std::make_pair(r, c), s).first;
      hess_rows_.push_back(r);
      hess_cols_.push_back(c);
    }
    hess_slot_.push_back(it->second);
  }

  void BuildHessianPattern() {
    std::map<std::pair<int, int>, int> slots;
    for (int k = 0; k < intervals_; ++k) {
      RegisterPoint(StateIndex(k), ControlIndex(k), &slots);
      RegisterPoint(MidpointIndex(k), ControlIndex(k), &slots);
      RegisterPoint(StateIndex(k + 1), ControlIndex(k), &slots);
    }
    const int base = StateIndex(intervals_);
    for (int a = 0; a < nx; ++a)
      for (int b = 0; b <= a; ++b) RegisterEntry(base + a, base + b, &slots);
  }

  // Adds the Hessian of w_r r(x, u) + sum_i w_a[i] a_i(x, u) at one point.
  void AddPointHessian(const double* x, const double* u, double wr, const double* wa,
                       double* values, int* c) const {
    using D2 = SecondOrderDual<nz>;
    D2 xd[nx], ud[nu], a[nq];
    for (int i = 0; i < nx; ++i) xd[i] = D2::Variable(x[i], i);
    for (int i = 0; i < nu; ++i) ud[i] = D2::Variable(u[i], nx + i);
    Model::Acceleration(xd, ud, a);
    D2 phi = wr * Model::RunningCost(xd, ud, a);
    for (int i = 0; i < nq; ++i) phi += wa[i] * a[i];
    for (int e = 0; e < D2::kTri; ++e) values[hess_slot_[(*c)++]] += phi.h[e];
  }

  void AddPointCostGradient(const double* z, int state_base, int k, double w,
                            double* grad) const {
    using D = Dual<double, nz>;
    D xd[nx], ud[nu], a[nq];
    const int control_base = ControlIndex(k);
    for (int i = 0; i < nx; ++i) xd[i] = Seed1<nz>(z[state_base + i], i);
    for (int i = 0; i < nu; ++i) ud[i] = Seed1<nz>(z[control_base + i], nx + i);
    Model::Acceleration(xd, ud, a);
    const D r = Model::RunningCost(xd, ud, a);
    for (int i = 0; i < nx; ++i) grad[state_base + i] += w * r.da[i];
    for (int i = 0; i < nu; ++i) grad[control_base + i] += w * r.da[nx + i];
  }

  // u = 0 and the free swing from x(0): classical RK4 with 16 substeps per half interval.
  void BuildInitialGuess() {
    initial_guess_.assign(num_variables(), 0.0);
    double x[nx];
    Model::InitialState(x);
    std::copy(x, x + nx, initial_guess_.begin());
    const double u[nu] = {};
    const int substeps = 16;
    const double hs = 0.5 * dt_ / substeps;
    for (int k = 0; k < intervals_; ++k) {
      for (int half = 0; half < 2; ++half) {
        for (int s = 0; s < substeps; ++s) {
          double k1[nx], k2[nx], k3[nx], k4[nx], tmp[nx];
          Rhs(x, u, k1);
          for (int i = 0; i < nx; ++i) tmp[i] = x[i] + 0.5 * hs * k1[i];
          Rhs(tmp, u, k2);
          for (int i = 0; i < nx; ++i) tmp[i] = x[i] + 0.5 * hs * k2[i];
          Rhs(tmp, u, k3);
          for (int i = 0; i < nx; ++i) tmp[i] = x[i] + hs * k3[i];
          Rhs(tmp, u, k4);
          for (int i = 0; i < nx; ++i) x[i] += hs / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
        const int base = half == 0 ? MidpointIndex(k) : StateIndex(k + 1);
        std::copy(x, x + nx, initial_guess_.begin() + base);
      }
    }
  }

  int intervals_;
  double dt_;
  std::vector<int> jac_rows_, jac_cols_;
  std::vector<int> hess_rows_, hess_cols_;
  std::vector<int> hess_slot_;  // slot of every local Hessian contribution, in evaluation order
  std::vector<double> initial_guess_;
  std::vector<double> solution_;
  double objective_ = 0.0;
  Ipopt::SolverReturn status_ = Ipopt::UNASSIGNED;
};

}  // namespace baselines

#endif  // DMOC_BENCH_BASELINES_HERMITE_SIMPSON_NLP_H_
