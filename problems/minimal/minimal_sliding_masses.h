// SM (Suh 5.1): two masses on springs to ground, moving along x, tied to equal displacement;
// the control u is a force along x on mass 1. One coordinate x = x1 = x2:
//
//   x = [x, x'],   (m1 + m2) x'' + (k1 + k2) x = u
//
// Descriptor model (bodies "mass1", "mass2" at y = 0, theta = 0; gravity (0, -g)):
//   q = [x1, y1, th1, x2, y2, th2] = [x, 0, 0, x, 0, 0]
//   lambda = [guide1.fn, guide1.m, guide2.fn, guide2.m, tie.f]
//   guide i = dae::TranslationalJoint with the ground as body i (axis through the origin along
//             +x, normal u = +y) and mass i as body j at its centre:
//             Phi = [u^T (p_mass - 0), 0 - th_mass] = [y_i, -th_i]. From M q'' - Phi_q^T lambda = f:
//             m_i y_i'' - fn = -m_i g  =>  fn = m_i g (the guide pushes the mass up);
//             I_i th_i'' + m = 0       =>  m = 0.
//             (With the mass as body i instead, fn = -m_i g and m = x_i m_i g: Phi1 then also
//             depends on th_i through the mass-fixed axis.)
//   tie     = LinearConstraint x1 - x2 = 0:  m1 x1'' = -k1 x1 + u + f,  m2 x2'' = -k2 x2 - f,
//             so f = m1 x'' + k1 x - u = -(m2 x'' + k2 x). (Suh's lambda is -f.)
#pragma once

#include "problems/minimal/minimal_model_base.h"

namespace problems {

class MinimalSlidingMasses : public MinimalModelBase<MinimalSlidingMasses> {
 public:
  MinimalSlidingMasses(double m1 = 10.0, double k1 = 20.0, double m2 = 5.0, double k2 = 10.0,
                       double g = kGravity);

  int ndof() const { return 1; }
  int nu_impl() const { return 1; }
  int nq_impl() const { return 6; }
  int nlambda_impl() const { return 5; }
  // Index of the tie multiplier in lambda (the one Suh's costs use).
  static constexpr int kTieIndex = 4;

  template <class T>
  void Accelerations(const T* x, const T* u, T* acc) const {
    acc[0] = (u[0] - (k1_ + k2_) * x[0]) / (m1_ + m2_);
  }
  template <class T>
  void Positions(const T* x, T* q) const {
    q[0] = x[0];
    q[1] = T(0.0);
    q[2] = T(0.0);
    q[3] = x[0];
    q[4] = T(0.0);
    q[5] = T(0.0);
  }
  template <class T>
  void Velocities(const T* x, T* v) const {
    v[0] = x[1];
    v[1] = T(0.0);
    v[2] = T(0.0);
    v[3] = x[1];
    v[4] = T(0.0);
    v[5] = T(0.0);
  }
  template <class T>
  void Reactions(const T* x, const T* u, T* lambda) const {
    T acc[1];
    Accelerations(x, u, acc);
    lambda[0] = T(m1_ * g_);
    lambda[1] = T(0.0);
    lambda[2] = T(m2_ * g_);
    lambda[3] = T(0.0);
    lambda[4] = m1_ * acc[0] + k1_ * x[0] - u[0];
  }
  double EnergyImpl(const double* x) const;

 private:
  double m1_, k1_, m2_, k2_, g_;
};

}  // namespace problems
