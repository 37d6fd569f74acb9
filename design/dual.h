// One-direction forward-mode dual numbers, x = v + d eps with eps^2 = 0: the design layer
// differentiates its mechanism data, state equations and functionals by seeding one direction at
// a time (a design variable, or one entry of the grid point's state). The equations are small
// (tens of entries), so a column of a Jacobian costs one evaluation and no tape.
#pragma once

#include <cmath>

#include <Eigen/Core>

namespace design {

struct Dual {
  double v = 0.0;  // value
  double d = 0.0;  // derivative along the seeded direction

  Dual() = default;
  Dual(double value) : v(value) {}  // NOLINT: constants promote implicitly in the templates
  Dual(double value, double derivative) : v(value), d(derivative) {}

  Dual& operator+=(const Dual& o) { v += o.v; d += o.d; return *this; }
  Dual& operator-=(const Dual& o) { v -= o.v; d -= o.d; return *this; }
  Dual& operator*=(const Dual& o) { d = d * o.v + v * o.d; v *= o.v; return *this; }
  Dual& operator/=(const Dual& o) {
    v /= o.v;
    d = (d - v * o.d) / o.v;
    return *this;
  }
};

inline Dual operator-(const Dual& a) { return {-a.v, -a.d}; }
inline Dual operator+(Dual a, const Dual& b) { return a += b; }
inline Dual operator-(Dual a, const Dual& b) { return a -= b; }
inline Dual operator*(Dual a, const Dual& b) { return a *= b; }
inline Dual operator/(Dual a, const Dual& b) { return a /= b; }
inline Dual operator+(Dual a, double b) { a.v += b; return a; }
inline Dual operator+(double a, Dual b) { b.v += a; return b; }
inline Dual operator-(Dual a, double b) { a.v -= b; return a; }
inline Dual operator-(double a, const Dual& b) { return {a - b.v, -b.d}; }
inline Dual operator*(const Dual& a, double b) { return {a.v * b, a.d * b}; }
inline Dual operator*(double a, const Dual& b) { return {a * b.v, a * b.d}; }
inline Dual operator/(const Dual& a, double b) { return {a.v / b, a.d / b}; }
inline Dual operator/(double a, const Dual& b) { return Dual(a) / b; }

// The double versions beside the Dual ones, so that templated code may call sin, cos, sqrt,
// atan2 unqualified for both scalars.
using std::abs;
using std::atan2;
using std::cos;
using std::exp;
using std::log;
using std::pow;
using std::sin;
using std::sqrt;
using std::tan;

inline Dual sin(const Dual& a) { return {std::sin(a.v), std::cos(a.v) * a.d}; }
inline Dual cos(const Dual& a) { return {std::cos(a.v), -std::sin(a.v) * a.d}; }
inline Dual sqrt(const Dual& a) {
  const double r = std::sqrt(a.v);
  return {r, a.d / (2.0 * r)};
}
inline Dual tan(const Dual& a) {
  const double t = std::tan(a.v);
  return {t, (1.0 + t * t) * a.d};
}
inline Dual exp(const Dual& a) {
  const double e = std::exp(a.v);
  return {e, e * a.d};
}
inline Dual log(const Dual& a) { return {std::log(a.v), a.d / a.v}; }
inline Dual abs(const Dual& a) { return a.v < 0.0 ? -a : a; }
// x^y; the derivative in y needs x > 0 (it is skipped when y carries none).
inline Dual pow(const Dual& x, const Dual& y) {
  const double p = std::pow(x.v, y.v);
  double d = x.d == 0.0 ? 0.0 : y.v * std::pow(x.v, y.v - 1.0) * x.d;
  if (y.d != 0.0) d += p * std::log(x.v) * y.d;
  return {p, d};
}
inline Dual atan2(const Dual& y, const Dual& x) {
  const double r2 = x.v * x.v + y.v * y.v;
  return {std::atan2(y.v, x.v), (x.v * y.d - y.v * x.d) / r2};
}

// Value of a double or a Dual, for code templated on the scalar.
inline double Value(double x) { return x; }
inline double Value(const Dual& x) { return x.v; }

template <class T>
using Vector = Eigen::Matrix<T, Eigen::Dynamic, 1>;
template <class T>
using Vec2 = Eigen::Matrix<T, 2, 1>;

}  // namespace design

namespace Eigen {
template <>
struct NumTraits<design::Dual> : NumTraits<double> {
  using Real = design::Dual;
  using NonInteger = design::Dual;
  using Nested = design::Dual;
  using Literal = design::Dual;
  enum { IsComplex = 0, IsInteger = 0, IsSigned = 1, RequireInitialization = 1, ReadCost = 2,
         AddCost = 2, MulCost = 3 };
};
}  // namespace Eigen
