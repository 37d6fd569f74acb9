// Forward-mode dual numbers for the collocation baseline.
//
// Dual<T, n> carries a value a and a gradient da (n directions): a + sum_i da_i eps_i with
// eps_i eps_j = 0. The dynamics and costs of a model are written once as templates and
// differentiated exactly: Dual<double, n> for Jacobians and gradients, SecondOrderDual
// (second_order_dual.h) for Hessians. (Dual nests, Dual<Dual<double, n>, n>, but stores the
// symmetric Hessian twice and the value n + 1 times.)
//
// Only what the minimal-coordinate models need is defined: + - * /, sin, cos. Kept apart from
// any dmoc code on purpose (the baseline must not share derivatives with the solver it judges).
#ifndef DMOC_BENCH_BASELINES_DUAL_H_
#define DMOC_BENCH_BASELINES_DUAL_H_

#include <array>
#include <cmath>

namespace baselines {

template <class T, int n>
struct Dual {
  T a{};
  std::array<T, n> da{};

  Dual() = default;
  Dual(double value) : a(value) {}  // NOLINT: constants mix freely with duals.
  Dual(const T& value, const std::array<T, n>& gradient) : a(value), da(gradient) {}
};

// Scalar type traits: the value of a (possibly nested) dual as a plain double.
inline double Value(double x) { return x; }
template <class T, int n>
double Value(const Dual<T, n>& x) {
  return Value(x.a);
}

template <class T, int n>
Dual<T, n> operator-(const Dual<T, n>& x) {
  Dual<T, n> r;
  r.a = -x.a;
  for (int i = 0; i < n; ++i) r.da[i] = -x.da[i];
  return r;
}

template <class T, int n>
Dual<T, n> operator+(const Dual<T, n>& x, const Dual<T, n>& y) {
  Dual<T, n> r;
  r.a = x.a + y.a;
  for (int i = 0; i < n; ++i) r.da[i] = x.da[i] + y.da[i];
  return r;
}

template <class T, int n>
Dual<T, n> operator-(const Dual<T, n>& x, const Dual<T, n>& y) {
  Dual<T, n> r;
  r.a = x.a - y.a;
  for (int i = 0; i < n; ++i) r.da[i] = x.da[i] - y.da[i];
  return r;
}

template <class T, int n>
Dual<T, n> operator*(const Dual<T, n>& x, const Dual<T, n>& y) {
  Dual<T, n> r;
  r.a = x.a * y.a;
  for (int i = 0; i < n; ++i) r.da[i] = x.da[i] * y.a + x.a * y.da[i];
  return r;
}

template <class T, int n>
Dual<T, n> operator/(const Dual<T, n>& x, const Dual<T, n>& y) {
  Dual<T, n> r;
  r.a = x.a / y.a;
  for (int i = 0; i < n; ++i) r.da[i] = (x.da[i] - r.a * y.da[i]) / y.a;
  return r;
}

// Mixed operations with a plain double (cheaper than promoting the constant).
template <class T, int n>
Dual<T, n> operator*(double c, const Dual<T, n>& x) {
  Dual<T, n> r;
  r.a = c * x.a;
  for (int i = 0; i < n; ++i) r.da[i] = c * x.da[i];
  return r;
}
template <class T, int n>
Dual<T, n> operator*(const Dual<T, n>& x, double c) {
  return c * x;
}
template <class T, int n>
Dual<T, n> operator/(const Dual<T, n>& x, double c) {
  return (1.0 / c) * x;
}
template <class T, int n>
Dual<T, n> operator+(const Dual<T, n>& x, double c) {
  Dual<T, n> r = x;
  r.a = r.a + c;
  return r;
}
template <class T, int n>
Dual<T, n> operator+(double c, const Dual<T, n>& x) {
  return x + c;
}
template <class T, int n>
Dual<T, n> operator-(const Dual<T, n>& x, double c) {
  return x + (-c);
}
template <class T, int n>
Dual<T, n> operator-(double c, const Dual<T, n>& x) {
  return (-x) + c;
}

template <class T, int n>
Dual<T, n>& operator+=(Dual<T, n>& x, const Dual<T, n>& y) {
  x = x + y;
  return x;
}

using std::cos;
using std::sin;

template <class T, int n>
Dual<T, n> sin(const Dual<T, n>& x) {
  const T s = sin(x.a);
  const T c = cos(x.a);
  Dual<T, n> r;
  r.a = s;
  for (int i = 0; i < n; ++i) r.da[i] = c * x.da[i];
  return r;
}

template <class T, int n>
Dual<T, n> cos(const Dual<T, n>& x) {
  const T s = sin(x.a);
  const T c = cos(x.a);
  Dual<T, n> r;
  r.a = c;
  for (int i = 0; i < n; ++i) r.da[i] = -s * x.da[i];
  return r;
}

// First-order seed: variable i of n with value v.
template <int n>
Dual<double, n> Seed1(double v, int i) {
  Dual<double, n> r(v);
  r.da[i] = 1.0;
  return r;
}

}  // namespace baselines

#endif  // DMOC_BENCH_BASELINES_DUAL_H_
