// CRTP base that implements the MinimalModel interface on doubles from a model's templated
// evaluation functions, which the reference solver also instantiates on dual numbers. A model
// `D` supplies, for any scalar T (x = [coordinates c, rates c'], ndof = nx / 2):
//   int ndof() const; int nu_impl() const; int nq_impl() const; int nlambda_impl() const;
//   void Accelerations(const T* x, const T* u, T* c_dd) const;           // c''
//   void Positions(const T* x, T* q) const;                              // descriptor q
//   void Velocities(const T* x, T* v) const;                             // descriptor q'
//   void Reactions(const T* x, const T* u, T* lambda) const;             // descriptor lambda
//   double EnergyImpl(const double* x) const;
// All catalogue models are autonomous, so t is unused.
#pragma once

#include <vector>

#include "problems/minimal/minimal_model.h"

namespace problems {

template <class D>
class MinimalModelBase : public MinimalModel {
 public:
  int nx() const override { return 2 * self().ndof(); }
  int nu() const override { return self().nu_impl(); }
  int nq() const override { return self().nq_impl(); }
  int nlambda() const override { return self().nlambda_impl(); }

  void Rhs(double, const Eigen::VectorXd& x, const Eigen::VectorXd& u,
           Eigen::VectorXd* dx) const override {
    const int n = self().ndof();
    dx->resize(2 * n);
    dx->head(n) = x.tail(n);
    self().Accelerations(x.data(), u.data(), dx->data() + n);
  }
  Eigen::VectorXd DescriptorPositions(const Eigen::VectorXd& x) const override {
    Eigen::VectorXd q(nq());
    self().Positions(x.data(), q.data());
    return q;
  }
  Eigen::VectorXd DescriptorVelocities(const Eigen::VectorXd& x) const override {
    Eigen::VectorXd v(nq());
    self().Velocities(x.data(), v.data());
    return v;
  }
  Eigen::VectorXd ReactionForces(double, const Eigen::VectorXd& x,
                                 const Eigen::VectorXd& u) const override {
    Eigen::VectorXd lambda(nlambda());
    self().Reactions(x.data(), u.data(), lambda.data());
    return lambda;
  }
  double Energy(const Eigen::VectorXd& x) const override { return self().EnergyImpl(x.data()); }

 private:
  const D& self() const { return static_cast<const D&>(*this); }
};

}  // namespace problems
