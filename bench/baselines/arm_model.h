// MP-3b in minimal coordinates, written for the collocation baseline (docs/catalogue.md §4).
//
// Two uniform links, masses m1, m2, half-lengths l1, l2, centroidal inertias Ji = mi li^2 / 3,
// absolute angles th1, th2, absolute torques u1 (on link 1), u2 (on link 2).
// State x = (th1, th2, w1, w2). Centres of mass
//   (X1, Y1) = l1 (cos th1, sin th1),  (X2, Y2) = 2 l1 (cos th1, sin th1) + l2 (cos th2, sin th2).
// Lagrange's equations in the absolute angles, with d = th1 - th2, c = 2 m2 l1 l2:
//   [ m1 l1^2 + J1 + 4 m2 l1^2   c cos d       ] [w1']   [ u1 - (m1 + 2 m2) g l1 cos th1 - c sin d w2^2 ]
//   [ c cos d                    m2 l2^2 + J2  ] [w2'] = [ u2 - m2 g l2 cos th2          + c sin d w1^2 ]
// Multipliers from the catalogue's descriptor equations (Suh's sign convention):
//   lambda3 = -m2 X2'',  lambda4 = -m2 (Y2'' + g),  lambda1 = lambda3 - m1 X1'',
//   lambda2 = lambda4 - m1 (Y1'' + g).
// Running cost r = u1^2 + u2^2 + 0.1 |lambda|^2; terminal penalty over all six descriptor
// coordinates (X1, Y1, th1, X2, Y2, th2) and their rates, target arm horizontal:
//   h = alpha/2 |q - q_d|^2 + beta/2 |q'|^2, q_d = (l1, 0, 0, 2 l1 + l2, 0, 0).
#ifndef DMOC_BENCH_BASELINES_ARM_MODEL_H_
#define DMOC_BENCH_BASELINES_ARM_MODEL_H_

#include <cmath>

#include "bench/baselines/dual.h"

namespace baselines {

struct ArmModel {
  static constexpr int nq = 2;
  static constexpr int nx = 4;
  static constexpr int nu = 2;
  static constexpr double kM1 = 1.0;
  static constexpr double kM2 = 1.0;
  static constexpr double kL1 = 0.5;
  static constexpr double kL2 = 0.5;
  static constexpr double kJ1 = kM1 * kL1 * kL1 / 3.0;
  static constexpr double kJ2 = kM2 * kL2 * kL2 / 3.0;
  static constexpr double kG = 9.81;
  static constexpr double kTf = 1.0;
  static constexpr double kLambdaWeight = 0.1;
  static constexpr double kAlpha = 100.0;
  static constexpr double kBeta = 100.0;
  static constexpr double kReferenceJ = 92.147570313;  // docs/catalogue.md §6.

  static void InitialState(double* x) {
    x[0] = -M_PI / 3.0;
    x[1] = -M_PI / 6.0;
    x[2] = 0.0;
    x[3] = 0.0;
  }

  // a = (w1', w2')(x, u): the 2x2 mass matrix solved by Cramer's rule.
  template <class T>
  static void Acceleration(const T* x, const T* u, T* a) {
    constexpr double c = 2.0 * kM2 * kL1 * kL2;
    constexpr double m11 = kM1 * kL1 * kL1 + kJ1 + 4.0 * kM2 * kL1 * kL1;
    constexpr double m22 = kM2 * kL2 * kL2 + kJ2;
    const T d = x[0] - x[1];
    const T m12 = c * cos(d);
    const T sd = sin(d);
    const T b1 = u[0] - ((kM1 + 2.0 * kM2) * kG * kL1) * cos(x[0]) - c * sd * x[3] * x[3];
    const T b2 = u[1] - (kM2 * kG * kL2) * cos(x[1]) + c * sd * x[2] * x[2];
    const T det = m11 * m22 - m12 * m12;
    a[0] = (m22 * b1 - m12 * b2) / det;
    a[1] = (m11 * b2 - m12 * b1) / det;
  }

  // Centre-of-mass accelerations (X1'', Y1'', X2'', Y2'') of both links given a.
  template <class T>
  static void CentreAccelerations(const T* x, const T* a, T* acc) {
    const T s1 = sin(x[0]), c1 = cos(x[0]);
    const T s2 = sin(x[1]), c2 = cos(x[1]);
    const T w1 = x[2], w2 = x[3];
    // Link 1 centre: l1 e(th1); the joint: 2 l1 e(th1); link 2 centre adds l2 e(th2).
    acc[0] = -kL1 * (s1 * a[0] + c1 * w1 * w1);
    acc[1] = kL1 * (c1 * a[0] - s1 * w1 * w1);
    acc[2] = 2.0 * acc[0] - kL2 * (s2 * a[1] + c2 * w2 * w2);
    acc[3] = 2.0 * acc[1] + kL2 * (c2 * a[1] - s2 * w2 * w2);
  }

  // lambda1..4 (Suh's convention) from the minimal state and a = Acceleration(x, u).
  template <class T>
  static void Multipliers(const T* x, const T* a, T* lambda) {
    T acc[4];
    CentreAccelerations(x, a, acc);
    lambda[2] = -kM2 * acc[2];
    lambda[3] = -kM2 * (acc[3] + kG);
    lambda[0] = lambda[2] - kM1 * acc[0];
    lambda[1] = lambda[3] - kM1 * (acc[1] + kG);
  }

  // r(x, u) given a = Acceleration(x, u) (the callers have it already).
  template <class T>
  static T RunningCost(const T* x, const T* u, const T* a) {
    T lambda[4];
    Multipliers(x, a, lambda);
    T r = u[0] * u[0] + u[1] * u[1];
    T l2 = lambda[0] * lambda[0];
    for (int i = 1; i < 4; ++i) l2 += lambda[i] * lambda[i];
    return r + kLambdaWeight * l2;
  }

  template <class T>
  static T TerminalCost(const T* x) {
    const T s1 = sin(x[0]), c1 = cos(x[0]);
    const T s2 = sin(x[1]), c2 = cos(x[1]);
    const T w1 = x[2], w2 = x[3];
    const T dq[6] = {kL1 * c1 - kL1,
                     kL1 * s1,
                     x[0],
                     2.0 * kL1 * c1 + kL2 * c2 - (2.0 * kL1 + kL2),
                     2.0 * kL1 * s1 + kL2 * s2,
                     x[1]};
    const T vq[6] = {-kL1 * s1 * w1,
                     kL1 * c1 * w1,
                     w1,
                     -2.0 * kL1 * s1 * w1 - kL2 * s2 * w2,
                     2.0 * kL1 * c1 * w1 + kL2 * c2 * w2,
                     w2};
    T p = dq[0] * dq[0];
    T v = vq[0] * vq[0];
    for (int i = 1; i < 6; ++i) {
      p += dq[i] * dq[i];
      v += vq[i] * vq[i];
    }
    return 0.5 * kAlpha * p + 0.5 * kBeta * v;
  }
};

}  // namespace baselines

#endif  // DMOC_BENCH_BASELINES_ARM_MODEL_H_
