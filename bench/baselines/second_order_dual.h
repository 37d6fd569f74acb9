// Second-order forward-mode numbers for the Hessians of the collocation baseline.
//
// SecondOrderDual<n> carries the value v, the gradient g (n) and the Hessian h (lower triangle,
// row-major, h[i (i + 1) / 2 + j] for j <= i) of a scalar with respect to n seeded variables.
//   product:  h(xy) = y h(x) + x h(y) + g(x) g(y)^T + g(y) g(x)^T
//   phi(x):   h(phi(x)) = phi'(x) h(x) + phi''(x) g(x) g(x)^T   (sin, cos, reciprocal)
// Cheaper than nesting Dual<Dual<double, n>, n> (dual.h) because the Hessian is stored once
// (symmetric) and the value is not carried n + 1 times; the models are the same templates.
#ifndef DMOC_BENCH_BASELINES_SECOND_ORDER_DUAL_H_
#define DMOC_BENCH_BASELINES_SECOND_ORDER_DUAL_H_

#include <cmath>

namespace baselines {

template <int n>
struct SecondOrderDual {
  static constexpr int kTri = n * (n + 1) / 2;
  double v = 0.0;
  double g[n] = {};
  double h[kTri] = {};

  SecondOrderDual() = default;
  SecondOrderDual(double value) : v(value) {}  // NOLINT: constants mix freely.

  static SecondOrderDual Variable(double value, int i) {
    SecondOrderDual r(value);
    r.g[i] = 1.0;
    return r;
  }
  double Hessian(int i, int j) const { return i >= j ? h[i * (i + 1) / 2 + j] : h[j * (j + 1) / 2 + i]; }
};

template <int n>
using SOD = SecondOrderDual<n>;

// phi(x) given phi, phi', phi'' at x.v.
template <int n>
SOD<n> Chain(const SOD<n>& x, double f0, double f1, double f2) {
  SOD<n> r;
  r.v = f0;
  for (int i = 0; i < n; ++i) r.g[i] = f1 * x.g[i];
  for (int i = 0, e = 0; i < n; ++i)
    for (int j = 0; j <= i; ++j, ++e) r.h[e] = f1 * x.h[e] + f2 * x.g[i] * x.g[j];
  return r;
}

template <int n>
SOD<n> operator-(const SOD<n>& x) {
  return Chain(x, -x.v, -1.0, 0.0);
}

template <int n>
SOD<n> operator+(const SOD<n>& x, const SOD<n>& y) {
  SOD<n> r;
  r.v = x.v + y.v;
  for (int i = 0; i < n; ++i) r.g[i] = x.g[i] + y.g[i];
  for (int e = 0; e < SOD<n>::kTri; ++e) r.h[e] = x.h[e] + y.h[e];
  return r;
}

template <int n>
SOD<n> operator-(const SOD<n>& x, const SOD<n>& y) {
  SOD<n> r;
  r.v = x.v - y.v;
  for (int i = 0; i < n; ++i) r.g[i] = x.g[i] - y.g[i];
  for (int e = 0; e < SOD<n>::kTri; ++e) r.h[e] = x.h[e] - y.h[e];
  return r;
}

template <int n>
SOD<n> operator*(const SOD<n>& x, const SOD<n>& y) {
  SOD<n> r;
  r.v = x.v * y.v;
  for (int i = 0; i < n; ++i) r.g[i] = x.g[i] * y.v + x.v * y.g[i];
  for (int i = 0, e = 0; i < n; ++i)
    for (int j = 0; j <= i; ++j, ++e)
      r.h[e] = y.v * x.h[e] + x.v * y.h[e] + x.g[i] * y.g[j] + y.g[i] * x.g[j];
  return r;
}

template <int n>
SOD<n> operator/(const SOD<n>& x, const SOD<n>& y) {
  const double inv = 1.0 / y.v;
  return x * Chain(y, inv, -inv * inv, 2.0 * inv * inv * inv);
}

template <int n>
SOD<n> operator*(double c, const SOD<n>& x) {
  SOD<n> r;
  r.v = c * x.v;
  for (int i = 0; i < n; ++i) r.g[i] = c * x.g[i];
  for (int e = 0; e < SOD<n>::kTri; ++e) r.h[e] = c * x.h[e];
  return r;
}
template <int n>
SOD<n> operator*(const SOD<n>& x, double c) {
  return c * x;
}
template <int n>
SOD<n> operator/(const SOD<n>& x, double c) {
  return (1.0 / c) * x;
}
template <int n>
SOD<n> operator+(const SOD<n>& x, double c) {
  SOD<n> r = x;
  r.v += c;
  return r;
}
template <int n>
SOD<n> operator+(double c, const SOD<n>& x) {
  return x + c;
}
template <int n>
SOD<n> operator-(const SOD<n>& x, double c) {
  return x + (-c);
}
template <int n>
SOD<n> operator-(double c, const SOD<n>& x) {
  return (-x) + c;
}
template <int n>
SOD<n>& operator+=(SOD<n>& x, const SOD<n>& y) {
  x = x + y;
  return x;
}

template <int n>
SOD<n> sin(const SOD<n>& x) {
  const double s = std::sin(x.v), c = std::cos(x.v);
  return Chain(x, s, c, -s);
}

template <int n>
SOD<n> cos(const SOD<n>& x) {
  const double s = std::sin(x.v), c = std::cos(x.v);
  return Chain(x, c, -s, -c);
}

}  // namespace baselines

#endif  // DMOC_BENCH_BASELINES_SECOND_ORDER_DUAL_H_
