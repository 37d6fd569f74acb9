// MP (Suh 5.3): two uniform links hanging from a ground pin, absolute angles, absolute torques
// (u1 on link 1, u2 on link 2). Link i: mass m_i, half-length l_i, inertia m_i l_i^2 / 3 about
// its centre; link 1 is pinned to ground at the origin, link 2 at link 1's distal end 2 l1 e1.
//
//   x = [th1, th2, th1', th2'],  e_i = (cos th_i, sin th_i),  e_i^perp = (-sin th_i, cos th_i)
//   R1 = l1 e1,  R2 = 2 l1 e1 + l2 e2
//
// Lagrange in absolute angles (T = 1/2 sum m_i |R_i'|^2 + I_i th_i'^2, V = g sum m_i y_i), with
//   a = m1 l1^2 + 4 m2 l1^2 + I1,  b = 2 m2 l1 l2,  c = m2 l2^2 + I2,  d = th1 - th2:
//   [ a        b cos d ] [th1'']   [ u1 - g (m1 + 2 m2) l1 cos th1 - b sin d th2'^2 ]
//   [ b cos d  c       ] [th2''] = [ u2 - g m2 l2 cos th2         + b sin d th1'^2 ]
//
// Descriptor quantities: q = [x1, y1, th1, x2, y2, th2] (centres of mass),
// lambda = [shoulder.fx, shoulder.fy, elbow.fx, elbow.fy]:
//   shoulder = link 1 at (-l1, 0) with the ground origin: force of the ground on link 1;
//   elbow    = link 1 at (+l1, 0) with link 2 at (-l2, 0): force of link 2 on link 1.
// Newton on link 2: m2 R2'' = -elbow + (0, -m2 g); on link 1: m1 R1'' = shoulder + elbow - (0, m1 g).
#pragma once

#include <cmath>

#include "problems/minimal/minimal_model_base.h"

namespace problems {

class MinimalTwoLinkArm : public MinimalModelBase<MinimalTwoLinkArm> {
 public:
  MinimalTwoLinkArm(double m1 = 1.0, double l1 = 0.5, double m2 = 1.0, double l2 = 0.5,
                    double g = kGravity);

  int ndof() const { return 2; }
  int nu_impl() const { return 2; }
  int nq_impl() const { return 6; }
  int nlambda_impl() const { return 4; }

  template <class T>
  void Accelerations(const T* x, const T* u, T* acc) const {
    using std::cos;
    using std::sin;
    const T cd = cos(x[0] - x[1]), sd = sin(x[0] - x[1]);
    const T m12 = b_ * cd;
    const T r1 = u[0] - g_ * (m1_ + 2.0 * m2_) * l1_ * cos(x[0]) - b_ * sd * x[3] * x[3];
    const T r2 = u[1] - g_ * m2_ * l2_ * cos(x[1]) + b_ * sd * x[2] * x[2];
    const T det = a_ * c_ - m12 * m12;
    acc[0] = (c_ * r1 - m12 * r2) / det;
    acc[1] = (a_ * r2 - m12 * r1) / det;
  }
  template <class T>
  void Positions(const T* x, T* q) const {
    using std::cos;
    using std::sin;
    const T c1 = cos(x[0]), s1 = sin(x[0]), c2 = cos(x[1]), s2 = sin(x[1]);
    q[0] = l1_ * c1;
    q[1] = l1_ * s1;
    q[2] = x[0];
    q[3] = 2.0 * l1_ * c1 + l2_ * c2;
    q[4] = 2.0 * l1_ * s1 + l2_ * s2;
    q[5] = x[1];
  }
  template <class T>
  void Velocities(const T* x, T* v) const {
    using std::cos;
    using std::sin;
    const T c1 = cos(x[0]), s1 = sin(x[0]), c2 = cos(x[1]), s2 = sin(x[1]);
    v[0] = -l1_ * s1 * x[2];
    v[1] = l1_ * c1 * x[2];
    v[2] = x[2];
    v[3] = -2.0 * l1_ * s1 * x[2] - l2_ * s2 * x[3];
    v[4] = 2.0 * l1_ * c1 * x[2] + l2_ * c2 * x[3];
    v[5] = x[3];
  }
  template <class T>
  void Reactions(const T* x, const T* u, T* lambda) const {
    using std::cos;
    using std::sin;
    T acc[2];
    Accelerations(x, u, acc);
    const T c1 = cos(x[0]), s1 = sin(x[0]), c2 = cos(x[1]), s2 = sin(x[1]);
    const T w1 = x[2] * x[2], w2 = x[3] * x[3];
    // Centre accelerations: d2/dt2 (l e) = l (th'' e^perp - th'^2 e).
    const T e1x = -s1 * acc[0] - c1 * w1, e1y = c1 * acc[0] - s1 * w1;
    const T e2x = -s2 * acc[1] - c2 * w2, e2y = c2 * acc[1] - s2 * w2;
    const T a1x = l1_ * e1x, a1y = l1_ * e1y;
    const T a2x = 2.0 * l1_ * e1x + l2_ * e2x, a2y = 2.0 * l1_ * e1y + l2_ * e2y;
    const T elbow_x = -m2_ * a2x, elbow_y = -m2_ * a2y - m2_ * g_;
    lambda[0] = m1_ * a1x - elbow_x;
    lambda[1] = m1_ * a1y + m1_ * g_ - elbow_y;
    lambda[2] = elbow_x;
    lambda[3] = elbow_y;
  }
  double EnergyImpl(const double* x) const;

 private:
  double m1_, l1_, m2_, l2_, g_;
  double a_, b_, c_;  // constant parts of the generalized mass matrix (header comment)
};

}  // namespace problems
