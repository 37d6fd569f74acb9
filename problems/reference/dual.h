// Forward-mode dual numbers for the reference solver's derivatives (no external AD library):
// Dual<T, N> = v + sum_k d_k eps_k with eps_k eps_l = 0, at most N directions. Nesting
// Dual<Dual<double, N>, N> gives second derivatives (Hessian of the Hamiltonian). Only the
// operations the minimal models use are provided: + - * /, sin, cos, sqrt.
#pragma once

#include <array>
#include <cmath>
#include <type_traits>

namespace problems {

template <class T, int N>
struct Dual {
  T v{};
  std::array<T, N> d{};

  Dual() = default;
  Dual(double c) : v(c) {}  // NOLINT: constants promote implicitly, as in the model templates
  template <class U = T, class = std::enable_if_t<!std::is_same<U, double>::value>>
  Dual(const T& c) : v(c) {}  // NOLINT
  // The variable number k of a seed: value c, derivative 1 in direction k.
  static Dual Variable(const T& c, int k) {
    Dual r;
    r.v = c;
    r.d[k] = T(1.0);
    return r;
  }

  Dual& operator+=(const Dual& o) {
    v += o.v;
    for (int k = 0; k < N; ++k) d[k] += o.d[k];
    return *this;
  }
  Dual& operator-=(const Dual& o) {
    v -= o.v;
    for (int k = 0; k < N; ++k) d[k] -= o.d[k];
    return *this;
  }
};

template <class T, int N>
Dual<T, N> operator-(const Dual<T, N>& a) {
  Dual<T, N> r;
  r.v = -a.v;
  for (int k = 0; k < N; ++k) r.d[k] = -a.d[k];
  return r;
}
template <class T, int N>
Dual<T, N> operator+(Dual<T, N> a, const Dual<T, N>& b) {
  return a += b;
}
template <class T, int N>
Dual<T, N> operator-(Dual<T, N> a, const Dual<T, N>& b) {
  return a -= b;
}
template <class T, int N>
Dual<T, N> operator*(const Dual<T, N>& a, const Dual<T, N>& b) {
  Dual<T, N> r;
  r.v = a.v * b.v;
  for (int k = 0; k < N; ++k) r.d[k] = a.d[k] * b.v + a.v * b.d[k];
  return r;
}
template <class T, int N>
Dual<T, N> operator/(const Dual<T, N>& a, const Dual<T, N>& b) {
  Dual<T, N> r;
  const T inv = T(1.0) / b.v;
  r.v = a.v * inv;
  for (int k = 0; k < N; ++k) r.d[k] = (a.d[k] - r.v * b.d[k]) * inv;
  return r;
}
// Mixed operations with plain doubles (the model constants).
template <class T, int N>
Dual<T, N> operator+(const Dual<T, N>& a, double b) {
  Dual<T, N> r = a;
  r.v = r.v + b;
  return r;
}
template <class T, int N>
Dual<T, N> operator+(double b, const Dual<T, N>& a) {
  return a + b;
}
template <class T, int N>
Dual<T, N> operator-(const Dual<T, N>& a, double b) {
  return a + (-b);
}
template <class T, int N>
Dual<T, N> operator-(double b, const Dual<T, N>& a) {
  return (-a) + b;
}
template <class T, int N>
Dual<T, N> operator*(const Dual<T, N>& a, double b) {
  Dual<T, N> r;
  r.v = a.v * b;
  for (int k = 0; k < N; ++k) r.d[k] = a.d[k] * b;
  return r;
}
template <class T, int N>
Dual<T, N> operator*(double b, const Dual<T, N>& a) {
  return a * b;
}
template <class T, int N>
Dual<T, N> operator/(const Dual<T, N>& a, double b) {
  return a * (1.0 / b);
}
template <class T, int N>
Dual<T, N> operator/(double b, const Dual<T, N>& a) {
  return Dual<T, N>(b) / a;
}

template <class T, int N>
Dual<T, N> sin(const Dual<T, N>& a) {
  using std::cos;
  using std::sin;
  Dual<T, N> r;
  r.v = sin(a.v);
  const T c = cos(a.v);
  for (int k = 0; k < N; ++k) r.d[k] = c * a.d[k];
  return r;
}
template <class T, int N>
Dual<T, N> cos(const Dual<T, N>& a) {
  using std::cos;
  using std::sin;
  Dual<T, N> r;
  r.v = cos(a.v);
  const T ms = -sin(a.v);
  for (int k = 0; k < N; ++k) r.d[k] = ms * a.d[k];
  return r;
}
template <class T, int N>
Dual<T, N> sqrt(const Dual<T, N>& a) {
  using std::sqrt;
  Dual<T, N> r;
  r.v = sqrt(a.v);
  const T h = T(0.5) / r.v;
  for (int k = 0; k < N; ++k) r.d[k] = h * a.d[k];
  return r;
}

}  // namespace problems
