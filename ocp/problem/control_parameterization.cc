#include "ocp/problem/control_parameterization.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include <Eigen/SparseCore>
#include <Eigen/SparseLU>

#include "common/input_error.h"

namespace ocp {

namespace {

std::string FormatTime(double t) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", t);
  return text;
}

// The four uniform cubic B-spline pieces on [0, 1] (active functions k..k+3 of interval k),
// and their derivatives in s.
void SplinePieces(double s, double* b) {
  const double r = 1.0 - s, s2 = s * s, s3 = s2 * s;
  b[0] = r * r * r / 6.0;
  b[1] = (3.0 * s3 - 6.0 * s2 + 4.0) / 6.0;
  b[2] = (-3.0 * s3 + 3.0 * s2 + 3.0 * s + 1.0) / 6.0;
  b[3] = s3 / 6.0;
}
void SplinePieceSlopes(double s, double* d) {
  const double r = 1.0 - s;
  d[0] = -0.5 * r * r;
  d[1] = 1.5 * s * s - 2.0 * s;
  d[2] = -1.5 * s * s + s + 0.5;
  d[3] = 0.5 * s * s;
}

// E_ab = int_0^1 b_a b_b ds: 4-point Gauss-Legendre is exact for the degree-6 products.
struct SplineElement {
  double e[4][4] = {};
  SplineElement() {
    const double x[4] = {-0.8611363115940526, -0.3399810435848563, 0.3399810435848563,
                         0.8611363115940526};
    const double w[4] = {0.3478548451374538, 0.6521451548625461, 0.6521451548625461,
                         0.3478548451374538};
    for (int i = 0; i < 4; ++i) {
      double b[4];
      SplinePieces(0.5 * (1.0 + x[i]), b);
      for (int a = 0; a < 4; ++a)
        for (int c = 0; c < 4; ++c) e[a][c] += 0.5 * w[i] * b[a] * b[c];
    }
  }
};
const SplineElement& Element() {
  static const SplineElement element;
  return element;
}

}  // namespace

const char* ControlKindName(ControlKind kind) {
  switch (kind) {
    case ControlKind::kPiecewiseConstant: return "piecewise_constant";
    case ControlKind::kPiecewiseLinear: return "piecewise_linear";
    case ControlKind::kCubicSpline: return "cubic_spline";
  }
  return "unknown";
}

bool ParseControlKind(const std::string& name, ControlKind* kind) {
  if (name == "piecewise_constant" || name == "pwc" || name == "constant") {
    *kind = ControlKind::kPiecewiseConstant;
    return true;
  }
  if (name == "piecewise_linear" || name == "pwl" || name == "linear") {
    *kind = ControlKind::kPiecewiseLinear;
    return true;
  }
  if (name == "cubic_spline" || name == "spline") {
    *kind = ControlKind::kCubicSpline;
    return true;
  }
  return false;
}

ControlParameterization::ControlParameterization(ControlKind kind, int nu, double t0, double tf,
                                                 int intervals)
    : kind_(kind), nu_(nu), intervals_(intervals), t0_(t0), tf_(tf) {
  if (intervals < 1)
    throw common::InputError("control", "need at least one interval, got " + std::to_string(intervals));
  if (nu < 1) throw common::InputError("control", "the model has no inputs");
  if (!(tf > t0)) throw common::InputError("control", "tf must be greater than t0");
  h_ = (tf - t0) / intervals;
  nodes_.resize(intervals + 1);
  // Nodes computed from the index (not accumulated), the last one exactly tf.
  for (int k = 0; k <= intervals; ++k) nodes_[k] = t0 + (tf - t0) * k / intervals;
  nodes_.back() = tf;
  // A horizon so long that (tf - t0) k overflows, or intervals so short that neighbouring nodes
  // round to one double, gives no grid: every later use (the spline's collocation matrix, the
  // integrator's breakpoints) needs finite, increasing nodes.
  for (int k = 0; k < intervals; ++k) {
    if (!std::isfinite(nodes_[k]) || !(nodes_[k + 1] > nodes_[k])) {
      throw common::InputError(
          "control", std::to_string(intervals) + " intervals on [" + FormatTime(t0) + ", " +
                         FormatTime(tf) + "] give no grid of finite, increasing times (node " +
                         std::to_string(k) + " is " + FormatTime(nodes_[k]) + ", node " +
                         std::to_string(k + 1) + " is " + FormatTime(nodes_[k + 1]) + ")");
    }
  }
  if (kind_ == ControlKind::kCubicSpline) {
    // Band Cholesky of the Gram matrix (bandwidth 3), once: G = L L^T.
    const int n = num_basis();
    std::vector<double> g(4 * n, 0.0);  // G(i, i - d) = g[4 i + d]
    const auto& e = Element().e;
    for (int k = 0; k < intervals_; ++k)
      for (int a = 0; a < 4; ++a)
        for (int b = 0; b <= a; ++b) g[4 * (k + a) + (a - b)] += h_ * e[a][b];
    chol_.assign(4 * n, 0.0);
    auto L = [&](int i, int j) -> double& { return chol_[4 * i + (i - j)]; };
    for (int i = 0; i < n; ++i) {
      for (int j = std::max(0, i - 3); j <= i; ++j) {
        double sum = g[4 * i + (i - j)];
        for (int m = std::max(0, i - 3); m < j; ++m) sum -= L(i, m) * L(j, m);
        L(i, j) = i == j ? std::sqrt(sum) : sum / L(j, j);
      }
    }
  }
}

int ControlParameterization::num_basis() const {
  switch (kind_) {
    case ControlKind::kPiecewiseConstant: return intervals_;
    case ControlKind::kPiecewiseLinear: return intervals_ + 1;
    case ControlKind::kCubicSpline: return intervals_ + 3;
  }
  return 0;
}

int ControlParameterization::num_active() const {
  switch (kind_) {
    case ControlKind::kPiecewiseConstant: return 1;
    case ControlKind::kPiecewiseLinear: return 2;
    case ControlKind::kCubicSpline: return 4;
  }
  return 0;
}

std::vector<double> ControlParameterization::Breakpoints() const {
  return std::vector<double>(nodes_.begin() + 1, nodes_.end() - 1);
}

int ControlParameterization::IntervalOf(double t) const {
  int k = static_cast<int>(std::floor((t - t0_) / h_));
  k = std::clamp(k, 0, intervals_ - 1);
  // Guard against rounding of (t - t0) / h near a node.
  while (k > 0 && t < nodes_[k]) --k;
  while (k < intervals_ - 1 && t >= nodes_[k + 1]) ++k;
  return k;
}

void ControlParameterization::BasisValues(double t, int interval, double* values) const {
  const double s = (t - nodes_[interval]) / h_;
  switch (kind_) {
    case ControlKind::kPiecewiseConstant:
      values[0] = 1.0;
      break;
    case ControlKind::kPiecewiseLinear:
      values[0] = 1.0 - s;
      values[1] = s;
      break;
    case ControlKind::kCubicSpline:
      SplinePieces(s, values);
      break;
  }
}

void ControlParameterization::BasisDerivatives(double t, int interval, double* values) const {
  switch (kind_) {
    case ControlKind::kPiecewiseConstant:
      values[0] = 0.0;
      break;
    case ControlKind::kPiecewiseLinear:
      values[0] = -1.0 / h_;
      values[1] = 1.0 / h_;
      break;
    case ControlKind::kCubicSpline:
      SplinePieceSlopes((t - nodes_[interval]) / h_, values);
      for (int a = 0; a < 4; ++a) values[a] /= h_;
      break;
  }
}

void ControlParameterization::Eval(const Eigen::VectorXd& c, double t, int interval,
                                   Eigen::VectorXd* u, Eigen::VectorXd* u_dot) const {
  const int k = std::clamp(interval, 0, intervals_ - 1);
  if (kind_ == ControlKind::kPiecewiseConstant) {
    *u = c.segment(k * nu_, nu_);
    if (u_dot) u_dot->setZero(nu_);
  } else if (kind_ == ControlKind::kCubicSpline) {
    const double s = (t - nodes_[k]) / h_;
    double b[4], d[4];
    SplinePieces(s, b);
    u->setZero(nu_);
    for (int a = 0; a < 4; ++a) *u += b[a] * c.segment((k + a) * nu_, nu_);
    if (u_dot) {
      SplinePieceSlopes(s, d);
      u_dot->setZero(nu_);
      for (int a = 0; a < 4; ++a) *u_dot += (d[a] / h_) * c.segment((k + a) * nu_, nu_);
    }
  } else {
    const double s = (t - nodes_[k]) / h_;
    const auto a = c.segment(k * nu_, nu_);
    const auto b = c.segment((k + 1) * nu_, nu_);
    *u = (1.0 - s) * a + s * b;
    if (u_dot) *u_dot = (b - a) / h_;
  }
}

Eigen::MatrixXd ControlParameterization::Sample(const Eigen::VectorXd& c,
                                                const std::vector<double>& times) const {
  Eigen::MatrixXd out(nu_, times.size());
  Eigen::VectorXd u;
  for (size_t i = 0; i < times.size(); ++i) {
    Eval(c, times[i], IntervalOf(times[i]), &u, nullptr);
    out.col(i) = u;
  }
  return out;
}

Eigen::VectorXd ControlParameterization::Interpolate(const dae::FunctionControl::Fn& u) const {
  Eigen::VectorXd c(num_parameters());
  if (kind_ == ControlKind::kCubicSpline) {
    // Collocation at t0, t0 + h/3, t1, ..., t_{N-1}, tf - h/3, tf (increasing; h/3 so that the
    // two extra points differ also for N = 1). Row i is the point, column the basis function.
    const int n = num_basis();
    std::vector<double> points;
    std::vector<int> pieces;
    points.push_back(t0_);
    pieces.push_back(0);
    points.push_back(t0_ + h_ / 3.0);
    pieces.push_back(0);
    for (int k = 1; k < intervals_; ++k) {
      points.push_back(nodes_[k]);
      pieces.push_back(k);
    }
    points.push_back(tf_ - h_ / 3.0);
    pieces.push_back(intervals_ - 1);
    points.push_back(tf_);
    pieces.push_back(intervals_ - 1);
    std::vector<Eigen::Triplet<double>> entries;
    for (int i = 0; i < n; ++i) {
      double b[4];
      BasisValues(points[i], pieces[i], b);
      for (int a = 0; a < 4; ++a)
        if (b[a] != 0.0) entries.emplace_back(i, pieces[i] + a, b[a]);
    }
    Eigen::SparseMatrix<double> A(n, n);
    A.setFromTriplets(entries.begin(), entries.end());
    Eigen::SparseLU<Eigen::SparseMatrix<double>> lu;
    lu.compute(A);
    // Nonsingular for every grid the constructor accepts (Schoenberg-Whitney); checked because
    // a failed factorisation's solve reads past its factors.
    if (lu.info() != Eigen::Success) {
      throw common::InputError("control", "the spline collocation matrix on " +
                                              std::to_string(intervals_) +
                                              " intervals is singular: " + lu.lastErrorMessage());
    }
    Eigen::MatrixXd values(n, nu_);
    for (int i = 0; i < n; ++i) {
      const Eigen::VectorXd v = u(points[i]);
      if (v.size() != nu_)
        throw common::InputError("control", "the function gives " + std::to_string(v.size()) +
                                             " values, expected " + std::to_string(nu_));
      values.row(i) = v.transpose();
    }
    const Eigen::MatrixXd coef = lu.solve(values);
    if (lu.info() != Eigen::Success) {
      throw common::InputError("control", "the spline collocation system could not be solved");
    }
    for (int k = 0; k < n; ++k) c.segment(k * nu_, nu_) = coef.row(k).transpose();
    return c;
  }
  for (int k = 0; k < num_basis(); ++k) {
    const double t = kind_ == ControlKind::kPiecewiseConstant ? 0.5 * (nodes_[k] + nodes_[k + 1])
                                                              : nodes_[k];
    c.segment(k * nu_, nu_) = u(t);
  }
  return c;
}

Eigen::VectorXd ControlParameterization::Constant(const Eigen::VectorXd& value) const {
  return value.replicate(num_basis(), 1);
}

Eigen::VectorXd ControlParameterization::ExpandBounds(const Eigen::VectorXd& per_input,
                                                      double fill) const {
  if (per_input.size() == 0) return Eigen::VectorXd::Constant(num_parameters(), fill);
  return Constant(per_input);
}

Eigen::VectorXd ControlParameterization::ApplyGram(const Eigen::VectorXd& c) const {
  if (kind_ == ControlKind::kPiecewiseConstant) return h_ * c;
  if (kind_ == ControlKind::kCubicSpline) {
    // Element by element: interval k couples basis functions k..k+3.
    const auto& e = Element().e;
    Eigen::VectorXd out = Eigen::VectorXd::Zero(c.size());
    for (int k = 0; k < intervals_; ++k)
      for (int a = 0; a < 4; ++a)
        for (int b = 0; b < 4; ++b)
          out.segment((k + a) * nu_, nu_) += (h_ * e[a][b]) * c.segment((k + b) * nu_, nu_);
    return out;
  }
  const int n = num_basis();
  Eigen::VectorXd out(c.size());
  for (int j = 0; j < nu_; ++j) {
    for (int k = 0; k < n; ++k) {
      const double diag = (k == 0 || k == n - 1) ? 2.0 : 4.0;
      double s = diag * c[index(k, j)];
      if (k > 0) s += c[index(k - 1, j)];
      if (k < n - 1) s += c[index(k + 1, j)];
      out[index(k, j)] = h_ / 6.0 * s;
    }
  }
  return out;
}

Eigen::VectorXd ControlParameterization::ApplyInverseGram(const Eigen::VectorXd& b) const {
  if (kind_ == ControlKind::kPiecewiseConstant) return b / h_;
  if (kind_ == ControlKind::kCubicSpline) {
    // L y = b, L^T x = y with the band factor, one pair of sweeps per input.
    const int n = num_basis();
    auto L = [&](int i, int j) { return chol_[4 * i + (i - j)]; };
    Eigen::VectorXd out(b.size());
    std::vector<double> y(n);
    for (int j = 0; j < nu_; ++j) {
      for (int i = 0; i < n; ++i) {
        double sum = b[index(i, j)];
        for (int m = std::max(0, i - 3); m < i; ++m) sum -= L(i, m) * y[m];
        y[i] = sum / L(i, i);
      }
      for (int i = n - 1; i >= 0; --i) {
        double sum = y[i];
        for (int m = i + 1; m <= std::min(n - 1, i + 3); ++m) sum -= L(m, i) * out[index(m, j)];
        out[index(i, j)] = sum / L(i, i);
      }
    }
    return out;
  }
  // Thomas algorithm on h/6 tridiag(1, 4, 1) (2 in the corners), one solve per input.
  const int n = num_basis();
  Eigen::VectorXd out(b.size());
  std::vector<double> cp(n), dp(n);
  for (int j = 0; j < nu_; ++j) {
    auto diag = [&](int k) { return ((k == 0 || k == n - 1) ? 2.0 : 4.0) * h_ / 6.0; };
    const double off = h_ / 6.0;
    double denom = diag(0);
    cp[0] = off / denom;
    dp[0] = b[index(0, j)] / denom;
    for (int k = 1; k < n; ++k) {
      denom = diag(k) - off * cp[k - 1];
      cp[k] = off / denom;
      dp[k] = (b[index(k, j)] - off * dp[k - 1]) / denom;
    }
    out[index(n - 1, j)] = dp[n - 1];
    for (int k = n - 2; k >= 0; --k) out[index(k, j)] = dp[k] - cp[k] * out[index(k + 1, j)];
  }
  return out;
}

}  // namespace ocp
