// The functions of a CollocationCase (collocation_case.h) on any scalar type, for the Radau
// collocation NLP (radau_nlp.h): the minimal model from problems/minimal evaluated with the
// spring torque added to its input, the running cost, the terminal penalty and the path
// function. y = [x (NX), u (NU), k] is the local vector of one evaluation point.
#pragma once

#include <cmath>
#include <type_traits>

#include "problems/minimal/minimal_pendulum.h"
#include "problems/minimal/minimal_sliding_masses.h"
#include "problems/minimal/minimal_two_link_arm.h"
#include "problems/reference/collocation_case.h"

namespace problems {

// Sizes of a minimal model's vectors at compile time (the model headers give them at run time).
template <class Model>
struct MinimalModelSizes;
template <>
struct MinimalModelSizes<MinimalPendulum> {
  static constexpr int nx = 2, nu = 1, nq = 3, nlambda = 2;
};
template <>
struct MinimalModelSizes<MinimalTwoLinkArm> {
  static constexpr int nx = 4, nu = 2, nq = 6, nlambda = 4;
};
template <>
struct MinimalModelSizes<MinimalSlidingMasses> {
  static constexpr int nx = 2, nu = 1, nq = 6, nlambda = 5;
};

template <class Model>
class CollocationFunctions {
 public:
  using Sizes = MinimalModelSizes<Model>;
  static constexpr int NX = Sizes::nx, NU = Sizes::nu;
  static constexpr int kNx = NX, kNu = NU, kLocal = NX + NU + 1;
  static constexpr int kNq = Sizes::nq, kNlambda = Sizes::nlambda;

  CollocationFunctions(const Model& model, const CollocationCase& c) : model_(model), case_(c) {
    if (c.alpha > 0.0 || c.beta > 0.0) {
      double xd[NX] = {};
      for (int i = 0; i < NX / 2; ++i) xd[i] = c.theta_target[i];
      model_.Positions(xd, q_target_);
    }
  }

  const CollocationCase& data() const { return case_; }

  // f = x' at y.
  template <class T>
  void Dynamics(const T* y, T* f) const {
    T u[NU];
    EffectiveInput(y, u);
    for (int i = 0; i < NX / 2; ++i) f[i] = y[NX / 2 + i];
    model_.Accelerations(y, u, f + NX / 2);
  }
  // The descriptor multipliers lambda(x, u_eff) (the model header's order).
  template <class T>
  void Reactions(const T* y, T* lambda) const {
    T u[NU];
    EffectiveInput(y, u);
    model_.Reactions(y, u, lambda);
  }
  // 1/2 (control_weight |u|^2 + lambda_weight |lambda_c|^2).
  template <class T>
  T Running(const T* y) const {
    T r = T(0.0);
    for (int j = 0; j < NU; ++j) r += case_.control_weight * (y[NX + j] * y[NX + j]);
    if (case_.lambda_weight > 0.0) {
      T lambda[kNlambda];
      Reactions(y, lambda);
      if constexpr (std::is_same<Model, MinimalSlidingMasses>::value) {
        const T& f = lambda[MinimalSlidingMasses::kTieIndex];
        r += case_.lambda_weight * (f * f);
      } else {
        for (int i = 0; i < kNlambda; ++i) r += case_.lambda_weight * (lambda[i] * lambda[i]);
      }
    }
    return 0.5 * r;
  }
  // h(x(tf)) = alpha/2 |q - q_d|^2 + beta/2 |q'|^2; y as above (only x is read).
  template <class T>
  T Terminal(const T* y) const {
    T h = T(0.0);
    if (!(case_.alpha > 0.0 || case_.beta > 0.0)) return h;
    T q[kNq], v[kNq];
    model_.Positions(y, q);
    model_.Velocities(y, v);
    for (int i = 0; i < kNq; ++i) {
      const T dq = q[i] - q_target_[i];
      h += (0.5 * case_.alpha) * (dq * dq) + (0.5 * case_.beta) * (v[i] * v[i]);
    }
    return h;
  }
  // |(lambda_0, lambda_1)|: the first joint's force (gravity included).
  template <class T>
  T Force(const T* y) const {
    using std::sqrt;
    T lambda[kNlambda];
    Reactions(y, lambda);
    return sqrt(lambda[0] * lambda[0] + lambda[1] * lambda[1]);
  }

 private:
  template <class T>
  void EffectiveInput(const T* y, T* u) const {
    for (int j = 0; j < NU; ++j) u[j] = y[NX + j];
    u[0] = u[0] - y[NX + NU] * y[0];
  }

  Model model_;
  CollocationCase case_;
  double q_target_[kNq] = {};
};

}  // namespace problems
