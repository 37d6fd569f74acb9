#include "ocp/control_parameterization.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "dae/input_error.h"

namespace ocp {

const char* ControlKindName(ControlKind kind) {
  return kind == ControlKind::kPiecewiseConstant ? "piecewise_constant" : "piecewise_linear";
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
  return false;
}

ControlParameterization::ControlParameterization(ControlKind kind, int nu, double t0, double tf,
                                                 int intervals)
    : kind_(kind), nu_(nu), intervals_(intervals), t0_(t0), tf_(tf) {
  if (intervals < 1)
    throw dae::InputError("control", "need at least one interval, got " + std::to_string(intervals));
  if (nu < 1) throw dae::InputError("control", "the model has no inputs");
  if (!(tf > t0)) throw dae::InputError("control", "tf must be greater than t0");
  h_ = (tf - t0) / intervals;
  nodes_.resize(intervals + 1);
  // Nodes computed from the index (not accumulated), the last one exactly tf.
  for (int k = 0; k <= intervals; ++k) nodes_[k] = t0 + (tf - t0) * k / intervals;
  nodes_.back() = tf;
}

int ControlParameterization::num_basis() const {
  return kind_ == ControlKind::kPiecewiseConstant ? intervals_ : intervals_ + 1;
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
  if (kind_ == ControlKind::kPiecewiseConstant) {
    values[0] = 1.0;
  } else {
    const double s = (t - nodes_[interval]) / h_;
    values[0] = 1.0 - s;
    values[1] = s;
  }
}

void ControlParameterization::Eval(const Eigen::VectorXd& c, double t, int interval,
                                   Eigen::VectorXd* u, Eigen::VectorXd* u_dot) const {
  const int k = std::clamp(interval, 0, intervals_ - 1);
  if (kind_ == ControlKind::kPiecewiseConstant) {
    *u = c.segment(k * nu_, nu_);
    if (u_dot) u_dot->setZero(nu_);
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
