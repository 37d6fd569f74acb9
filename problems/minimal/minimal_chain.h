// CH-N: N identical uniform links (mass m, half-length l, inertia m l^2 / 3) in a chain hanging
// from a ground pin at the origin, revolute joints between neighbours, an absolute torque u_i on
// every link. Absolute angles th_i, e_i = (cos th_i, sin th_i), e_i^perp = (-sin th_i, cos th_i):
//
//   R_i = sum_k a_ik e_k,   a_ik = 2 l (k < i),  l (k = i),  0 (k > i)
//
// Lagrange with T = 1/2 sum_i (m |R_i'|^2 + I th_i'^2), V = g m sum_i y_i:
//   sum_k M_jk(th) th_k'' = u_j - c_j cos th_j - sum_k mu_jk sin(th_j - th_k) th_k'^2,
//   M_jk = mu_jk cos(th_j - th_k) + I delta_jk,  mu_jk = m sum_i a_ij a_ik,  c_j = g m sum_i a_ij,
// solved by a small dense LDL^T every call.
//
// x = [th_1..th_N, th_1'..th_N'].  Descriptor: q = [x_1, y_1, th_1, ..., x_N, y_N, th_N];
// lambda = [joint1.fx, joint1.fy, ..., jointN.fx, jointN.fy]:
//   joint 1 = link 1 at (-l, 0) with the ground origin: force of the ground on link 1;
//   joint k = link k-1 at (+l, 0) with link k at (-l, 0): force of link k on link k-1.
// Newton from the free end: F_i = m R_i'' + (0, m g) + F_{i+1} (F_{N+1} = 0) is the force link
// i-1 (or the ground) exerts on link i, so joint 1 = F_1 and joint k = -F_k.
#pragma once

#include <cmath>
#include <vector>

#include "problems/minimal/minimal_model_base.h"
#include "problems/minimal/small_ldlt.h"

namespace problems {

class MinimalChain : public MinimalModelBase<MinimalChain> {
 public:
  explicit MinimalChain(int n, double m = 1.0, double l = 0.25, double g = kGravity);

  int ndof() const { return n_; }
  int nu_impl() const { return n_; }
  int nq_impl() const { return 3 * n_; }
  int nlambda_impl() const { return 2 * n_; }
  int links() const { return n_; }
  double half_length() const { return l_; }

  template <class T>
  void Accelerations(const T* x, const T* u, T* acc) const {
    using std::cos;
    using std::sin;
    const int n = n_;
    const T* th = x;
    const T* w = x + n;
    std::vector<T> mass(n * n), rhs(n);
    for (int j = 0; j < n; ++j) {
      rhs[j] = u[j] - c_[j] * cos(th[j]);
      for (int k = 0; k < n; ++k) {
        const double mu = mu_[j * n + k];
        if (k == j) {
          mass[j * n + k] = T(mu + inertia_);
          continue;
        }
        mass[j * n + k] = mu * cos(th[j] - th[k]);
        rhs[j] = rhs[j] - mu * sin(th[j] - th[k]) * w[k] * w[k];
      }
    }
    SolveSpd(n, &mass, &rhs);
    for (int j = 0; j < n; ++j) acc[j] = rhs[j];
  }
  template <class T>
  void Positions(const T* x, T* q) const {
    using std::cos;
    using std::sin;
    T px = T(0.0), py = T(0.0);  // proximal pin of link i
    for (int i = 0; i < n_; ++i) {
      const T c = cos(x[i]), s = sin(x[i]);
      q[3 * i] = px + l_ * c;
      q[3 * i + 1] = py + l_ * s;
      q[3 * i + 2] = x[i];
      px = px + 2.0 * l_ * c;
      py = py + 2.0 * l_ * s;
    }
  }
  template <class T>
  void Velocities(const T* x, T* v) const {
    using std::cos;
    using std::sin;
    T px = T(0.0), py = T(0.0);
    for (int i = 0; i < n_; ++i) {
      const T w = x[n_ + i];
      const T vx = -sin(x[i]) * w, vy = cos(x[i]) * w;  // e_i' = th_i' e_i^perp
      v[3 * i] = px + l_ * vx;
      v[3 * i + 1] = py + l_ * vy;
      v[3 * i + 2] = w;
      px = px + 2.0 * l_ * vx;
      py = py + 2.0 * l_ * vy;
    }
  }
  template <class T>
  void Reactions(const T* x, const T* u, T* lambda) const {
    using std::cos;
    using std::sin;
    const int n = n_;
    std::vector<T> acc(n), ax(n), ay(n);
    Accelerations(x, u, acc.data());
    T px = T(0.0), py = T(0.0);  // acceleration of the proximal pin of link i
    for (int i = 0; i < n; ++i) {
      const T c = cos(x[i]), s = sin(x[i]), w2 = x[n + i] * x[n + i];
      const T ex = -s * acc[i] - c * w2, ey = c * acc[i] - s * w2;  // e_i''
      ax[i] = px + l_ * ex;
      ay[i] = py + l_ * ey;
      px = px + 2.0 * l_ * ex;
      py = py + 2.0 * l_ * ey;
    }
    T fx = T(0.0), fy = T(0.0);  // F_{i+1}
    for (int i = n - 1; i >= 0; --i) {
      fx = m_ * ax[i] + fx;
      fy = m_ * ay[i] + m_ * g_ + fy;
      const double sign = i == 0 ? 1.0 : -1.0;
      lambda[2 * i] = sign * fx;
      lambda[2 * i + 1] = sign * fy;
    }
  }
  double EnergyImpl(const double* x) const;

 private:
  int n_;
  double m_, l_, g_, inertia_;
  std::vector<double> mu_;  // n x n row-major, header comment
  std::vector<double> c_;   // n
};

}  // namespace problems
