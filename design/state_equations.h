// The four state equations of a driven mechanism at one input value alpha, written as residuals
// R(U, b) = 0 of the grid point's state U = (q, q', q'', lambda) (rows: nlambda = nq each):
//
//   position      Phi(q, b, alpha)                                   joints, then drivers
//   velocity      Phi_q q' + Phi_alpha alpha'
//   acceleration  Phi_q q'' + (Phi_q q')_q q' + Phi_alpha alpha''    (drivers are linear in alpha)
//   force         M q'' - f(q, b) - Phi_q^T lambda                   one row per coordinate
//
// Templated on the scalar so that seeding a Dual in one entry of U or b gives one column of the
// Jacobians R_U and R_b exactly (the adjoint of design/sensitivity.h). The joint kinematics are the
// closed forms of dae/body_point.h: p = r + A s, p' = r' + A' s theta',
// p'' = r'' + A' s theta'' - A s theta'^2. Applied forces: gravity on every body.
#pragma once

#include "design/mechanism.h"

namespace design {

struct InputRates {
  double alpha_rate = 1.0;   // alpha'
  double alpha_accel = 0.0;  // alpha''
};

template <class T>
struct PointMotion {
  Vec2<T> p, v, a;  // position, velocity, acceleration
  Vec2<T> arm_derivative;  // A'(theta) s (zero for the ground): the point's Jacobian column in theta
};

// Motion of the point s of `body` (s fixed on the ground when body is kGround).
template <class T, class S>
PointMotion<T> MovePoint(int body, const Vec2<S>& s, const Vector<T>& q, const Vector<T>& v,
                         const Vector<T>& a) {
  PointMotion<T> m;
  if (body == kGround) {
    m.p = s.template cast<T>();
    m.v.setZero();
    m.a.setZero();
    m.arm_derivative.setZero();
    return m;
  }
  using std::cos;
  using std::sin;
  const int o = 3 * body;
  const T c = cos(q[o + 2]), sn = sin(q[o + 2]);
  const Vec2<T> arm(c * s.x() - sn * s.y(), sn * s.x() + c * s.y());
  const Vec2<T> darm(-arm.y(), arm.x());
  const T w = v[o + 2];
  m.p = q.template segment<2>(o) + arm;
  m.v = v.template segment<2>(o) + darm * w;
  m.a = a.template segment<2>(o) + darm * a[o + 2] - arm * (w * w);
  m.arm_derivative = darm;
  return m;
}

template <class T>
T Angle(const Vector<T>& x, int body) {
  return body == kGround ? T(0.0) : x[3 * body + 2];
}

// Writes the 4 * nq residuals into r (sized by the caller or here). D: the data's scalar (double
// or T).
template <class T, class D>
void StateResiduals(const MechanismData<D>& m, const Vector<T>& q, const Vector<T>& v,
                    const Vector<T>& a, const Vector<T>& lambda, double alpha,
                    const InputRates& rates, Vector<T>* r) {
  const int n = m.nq();
  r->setZero(4 * n);
  T* pos = r->data();
  T* vel = pos + n;
  T* acc = vel + n;
  T* force = acc + n;
  int row = 0;
  for (const auto& j : m.joints) {
    const PointMotion<T> pi = MovePoint<T>(j.body_i, j.s_i, q, v, a);
    const PointMotion<T> pj = MovePoint<T>(j.body_j, j.s_j, q, v, a);
    const Vec2<T> l = lambda.template segment<2>(row);
    for (int k = 0; k < 2; ++k) {
      pos[row + k] = pi.p[k] - pj.p[k];
      vel[row + k] = pi.v[k] - pj.v[k];
      acc[row + k] = pi.a[k] - pj.a[k];
    }
    // Phi_q^T lambda: +[l; (A' s_i).l] on body i, -[l; (A' s_j).l] on body j.
    const int bodies[2] = {j.body_i, j.body_j};
    const Vec2<T>* darms[2] = {&pi.arm_derivative, &pj.arm_derivative};
    for (int side = 0; side < 2; ++side) {
      if (bodies[side] == kGround) continue;
      const double sign = side == 0 ? 1.0 : -1.0;
      const int o = 3 * bodies[side];
      force[o] -= sign * l[0];
      force[o + 1] -= sign * l[1];
      force[o + 2] -= sign * darms[side]->dot(l);
    }
    row += 2;
  }
  for (const auto& d : m.drivers) {
    pos[row] = Angle(q, d.body_i) - Angle(q, d.body_j) - d.offset - d.rate * alpha;
    vel[row] = Angle(v, d.body_i) - Angle(v, d.body_j) - d.rate * rates.alpha_rate;
    acc[row] = Angle(a, d.body_i) - Angle(a, d.body_j) - d.rate * rates.alpha_accel;
    if (d.body_i != kGround) force[3 * d.body_i + 2] -= lambda[row];
    if (d.body_j != kGround) force[3 * d.body_j + 2] += lambda[row];
    ++row;
  }
  for (size_t k = 0; k < m.bodies.size(); ++k) {
    const int o = 3 * static_cast<int>(k);
    const auto& body = m.bodies[k];
    force[o] += body.mass * (a[o] - m.gravity.x());
    force[o + 1] += body.mass * (a[o + 1] - m.gravity.y());
    force[o + 2] += body.inertia * a[o + 2];
  }
}

}  // namespace design
