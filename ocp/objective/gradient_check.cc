#include "ocp/objective/gradient_check.h"

#include <cmath>
#include <cstdio>
#include <random>

namespace ocp {

namespace {

std::string Format(const char* fmt, double a, double b = 0, double c = 0, double d = 0) {
  char buf[256];
  std::snprintf(buf, sizeof(buf), fmt, a, b, c, d);
  return buf;
}

// A smooth direction: a few low-frequency sines over the coefficient index.
Eigen::VectorXd SmoothDirection(int n, unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  double amp[4], phase[4];
  for (int j = 0; j < 4; ++j) {
    amp[j] = uni(gen) / (1.0 + j);
    phase[j] = 3.14159265358979 * uni(gen);
  }
  Eigen::VectorXd d(n);
  for (int i = 0; i < n; ++i) {
    const double s = n > 1 ? static_cast<double>(i) / (n - 1) : 0.0;
    d[i] = 0.3 * uni(gen);
    for (int j = 0; j < 4; ++j) d[i] += amp[j] * std::sin((j + 1) * 3.14159265358979 * s + phase[j]);
  }
  const double m = d.lpNorm<Eigen::Infinity>();
  return m > 0 ? Eigen::VectorXd(d / m) : Eigen::VectorXd(Eigen::VectorXd::Ones(n));
}

}  // namespace

double LogLogSlope(const std::vector<double>& x, const std::vector<double>& y) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int n = 0;
  for (size_t i = 0; i < x.size() && i < y.size(); ++i) {
    if (!(x[i] > 0) || !(y[i] > 0)) continue;
    const double lx = std::log(x[i]), ly = std::log(y[i]);
    sx += lx;
    sy += ly;
    sxx += lx * lx;
    sxy += lx * ly;
    ++n;
  }
  if (n < 2) return NAN;
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

// long: the report is built in the order it is printed (the adjoint gradient, the central
// differences per component, the Taylor test); each part appends to the same log.
GradientCheckReport CheckGradient(Objective* objective, const Eigen::VectorXd& c,
                                  const GradientCheckOptions& options) {
  GradientCheckReport r;
  const int n = objective->num_parameters();
  std::string err;
  if (!objective->Evaluate(c, &r.cost, &r.gradient, &err)) {
    r.ok = false;
    r.error = "evaluation at c: " + err;
    r.log = r.error + "\n";
    return r;
  }
  r.log += Format("J(c) = %.12g, |dJ/dc|_inf = %.6g\n", r.cost,
                  r.gradient.lpNorm<Eigen::Infinity>());

  // 1. Central differences.
  r.components = options.components;
  if (r.components.empty())
    for (int i = 0; i < n; ++i) r.components.push_back(i);
  r.fd_gradient = Eigen::VectorXd::Constant(n, NAN);
  double max_abs_fd = 0.0, max_diff = 0.0;
  if (!r.components.empty()) r.log += "  k          adjoint               central FD            rel. diff\n";
  for (int i : r.components) {
    const double h = options.fd_step * std::max(1.0, std::abs(c[i]));
    auto central = [&](double step, double* d) {
      Eigen::VectorXd cp = c, cm = c;
      cp[i] += step;
      cm[i] -= step;
      double jp = 0, jm = 0;
      if (!objective->Evaluate(cp, &jp, nullptr, &err) ||
          !objective->Evaluate(cm, &jm, nullptr, &err))
        return false;
      *d = (jp - jm) / (2.0 * step);
      return true;
    };
    double d1 = 0.0, d2 = 0.0;
    if (!central(h, &d1) || (options.richardson && !central(2.0 * h, &d2))) {
      r.ok = false;
      r.error = "evaluation for component " + std::to_string(i) + ": " + err;
      r.log += r.error + "\n";
      return r;
    }
    r.fd_gradient[i] = options.richardson ? (4.0 * d1 - d2) / 3.0 : d1;
    max_abs_fd = std::max(max_abs_fd, std::abs(r.fd_gradient[i]));
  }
  for (int i : r.components) {
    const double d = std::abs(r.gradient[i] - r.fd_gradient[i]);
    if (d >= max_diff) {
      max_diff = d;
      r.worst_component = i;
    }
    r.log += Format("%5.0f  %21.14e  %21.14e  %9.2e\n", i, r.gradient[i], r.fd_gradient[i],
                    d / std::max(max_abs_fd, 1e-300));
  }
  r.max_relative_error = max_abs_fd > 0 ? max_diff / max_abs_fd : max_diff;
  if (!r.components.empty())
    r.log += Format("max relative error %.3e (component %.0f)\n", r.max_relative_error,
                    r.worst_component);

  // 2. Taylor test.
  if (!options.taylor_steps.empty()) {
    r.direction = options.direction.size() == n
                      ? options.direction
                      : Eigen::VectorXd(options.direction_scale * SmoothDirection(n, options.seed));
    const double slope0 = r.gradient.dot(r.direction);
    r.log += Format("Taylor test, dJ/dc . d = %.12g\n           e            R(e)      local slope\n",
                    slope0);
    for (double e : options.taylor_steps) {
      double je = 0.0;
      if (!objective->Evaluate(c + e * r.direction, &je, nullptr, &err)) {
        r.ok = false;
        r.error = "Taylor evaluation at e = " + Format("%g", e) + ": " + err;
        r.log += r.error + "\n";
        return r;
      }
      const double rem = std::abs(je - r.cost - e * slope0);
      r.taylor_steps.push_back(e);
      r.taylor_remainders.push_back(rem);
      const size_t m = r.taylor_steps.size();
      const double local =
          m > 1 ? LogLogSlope({r.taylor_steps[m - 2], e}, {r.taylor_remainders[m - 2], rem}) : NAN;
      r.log += Format("  %10.3e  %14.6e  %8.3f\n", e, rem, local);
    }
    r.taylor_slope = LogLogSlope(r.taylor_steps, r.taylor_remainders);
    r.log += Format("fitted slope %.3f (2 for a correct gradient, 1 for a wrong one)\n",
                    r.taylor_slope);
  }
  return r;
}

}  // namespace ocp
