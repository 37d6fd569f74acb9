// PD (Suh 5.2): a uniform rod of mass m, half-length l (centre of mass at l from the ground pin),
// inertia m l^2 / 3 about its centre, pinned to ground at the origin, torque u on the rod.
//
//   x = [theta, theta'],   theta'' = -(3 g / (4 l)) cos(theta) + 3 u / (4 m l^2)   (Suh eq. 5.14)
//
// Descriptor quantities (body "rod", joint "pin" = rod at body-fixed (-l, 0) with the ground
// origin):  q = [x, y, theta] = [l cos(theta), l sin(theta), theta],
//           lambda = [pin.fx, pin.fy] = force of the ground on the rod = m R'' + (0, m g)
// (hanging at rest: (0, m g); Suh's lambda is the negative of this).
#pragma once

#include <cmath>

#include "problems/minimal/minimal_model_base.h"

namespace problems {

class MinimalPendulum : public MinimalModelBase<MinimalPendulum> {
 public:
  MinimalPendulum(double m = 10.0, double l = 1.0, double g = kGravity);

  int ndof() const { return 1; }
  int nu_impl() const { return 1; }
  int nq_impl() const { return 3; }
  int nlambda_impl() const { return 2; }
  double mass() const { return m_; }
  double half_length() const { return l_; }

  template <class T>
  void Accelerations(const T* x, const T* u, T* acc) const {
    using std::cos;
    acc[0] = -(3.0 * g_ / (4.0 * l_)) * cos(x[0]) + (3.0 / (4.0 * m_ * l_ * l_)) * u[0];
  }
  template <class T>
  void Positions(const T* x, T* q) const {
    using std::cos;
    using std::sin;
    q[0] = l_ * cos(x[0]);
    q[1] = l_ * sin(x[0]);
    q[2] = x[0];
  }
  template <class T>
  void Velocities(const T* x, T* v) const {
    using std::cos;
    using std::sin;
    v[0] = -l_ * sin(x[0]) * x[1];
    v[1] = l_ * cos(x[0]) * x[1];
    v[2] = x[1];
  }
  template <class T>
  void Reactions(const T* x, const T* u, T* lambda) const {
    using std::cos;
    using std::sin;
    T acc[1];
    Accelerations(x, u, acc);
    const T c = cos(x[0]), s = sin(x[0]), w2 = x[1] * x[1];
    // Newton on the rod: m R'' = lambda + (0, -m g), R = l (cos, sin).
    lambda[0] = m_ * l_ * (-s * acc[0] - c * w2);
    lambda[1] = m_ * l_ * (c * acc[0] - s * w2) + m_ * g_;
  }
  double EnergyImpl(const double* x) const;

 private:
  double m_, l_, g_;
};

}  // namespace problems
