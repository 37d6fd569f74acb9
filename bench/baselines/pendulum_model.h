// PD-2b in minimal coordinates, written for the collocation baseline (docs/catalogue.md §3).
//
// Uniform rod, mass m, half-length l (centre of mass at l from the ground pin), I = m l^2 / 3.
// State x = (theta, omega), control u (torque on the rod). Pin inertia I + m l^2 = 4/3 m l^2:
//   theta'' = -(3 g / (4 l)) cos(theta) + 3 u / (4 m l^2)                     (Suh eq. 5.14)
// Descriptor position of the centre of mass: X = l cos(theta), Y = l sin(theta), so
//   X'' = -l (sin(theta) theta'' + cos(theta) omega^2),  Y'' = l (cos(theta) theta'' - sin(theta) omega^2)
// and the multipliers of the catalogue equations m X'' + lambda1 = 0, m Y'' + lambda2 + m g = 0:
//   lambda1 = -m X'',  lambda2 = -m g - m Y''   (Suh's sign: hanging at rest lambda2 = -m g).
// Running cost r = u^2 + lambda1^2 + lambda2^2 (J = h + 1/2 int r dt); terminal penalty
//   h = alpha/2 |(X, Y, theta) - (l cos th_d, l sin th_d, th_d)|^2 + beta/2 |(X', Y', theta')|^2,
// with |(X', Y', theta')|^2 = (l^2 + 1) omega^2.
#ifndef DMOC_BENCH_BASELINES_PENDULUM_MODEL_H_
#define DMOC_BENCH_BASELINES_PENDULUM_MODEL_H_

#include "bench/baselines/dual.h"

namespace baselines {

struct PendulumModel {
  static constexpr int nq = 1;
  static constexpr int nx = 2;
  static constexpr int nu = 1;
  static constexpr double kM = 10.0;
  static constexpr double kL = 1.0;
  static constexpr double kG = 9.81;
  static constexpr double kTf = 1.0;
  static constexpr double kThetaTarget = -1.57;
  static constexpr double kAlpha = 100.0;
  static constexpr double kBeta = 100.0;
  static constexpr double kReferenceJ = 4909.7387614;  // docs/catalogue.md §6.

  static void InitialState(double* x) {
    x[0] = -0.5236;
    x[1] = 1.0;
  }

  // a = theta''(x, u).
  template <class T>
  static void Acceleration(const T* x, const T* u, T* a) {
    a[0] = (-3.0 * kG / (4.0 * kL)) * cos(x[0]) + (3.0 / (4.0 * kM * kL * kL)) * u[0];
  }

  // r(x, u) given a = Acceleration(x, u) (the callers have it already).
  template <class T>
  static T RunningCost(const T* x, const T* u, const T* a) {
    const T s = sin(x[0]);
    const T c = cos(x[0]);
    const T w2 = x[1] * x[1];
    const T xdd = -kL * (s * a[0] + c * w2);
    const T ydd = kL * (c * a[0] - s * w2);
    const T lambda1 = -kM * xdd;
    const T lambda2 = -kM * kG - kM * ydd;
    return u[0] * u[0] + lambda1 * lambda1 + lambda2 * lambda2;
  }

  template <class T>
  static T TerminalCost(const T* x) {
    const T dx = kL * cos(x[0]) - kL * std::cos(kThetaTarget);
    const T dy = kL * sin(x[0]) - kL * std::sin(kThetaTarget);
    const T dth = x[0] - kThetaTarget;
    const T w2 = x[1] * x[1];
    return 0.5 * kAlpha * (dx * dx + dy * dy + dth * dth) + 0.5 * kBeta * (kL * kL + 1.0) * w2;
  }
};

}  // namespace baselines

#endif  // DMOC_BENCH_BASELINES_PENDULUM_MODEL_H_
