#include "bench/baselines/self_check.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include "bench/baselines/arm_model.h"
#include "bench/baselines/hermite_simpson_nlp.h"
#include "bench/baselines/pendulum_model.h"

namespace baselines {
namespace {

// Rounding of O(100 N m) terms; central differences with steps 1e-5..1e-6 in O(1) variables.
constexpr double kResidualTolerance = 1e-10;
constexpr double kDerivativeTolerance = 1e-6;

double RelativeError(double approx, double exact) {
  return std::fabs(approx - exact) / std::max(1.0, std::fabs(exact));
}

double DescriptorResidual(const PendulumModel&, std::mt19937* rng) {
  using P = PendulumModel;
  std::uniform_real_distribution<double> uniform(-3.0, 3.0);
  double worst = 0.0;
  for (int t = 0; t < 100; ++t) {
    const double x[2] = {uniform(*rng), uniform(*rng)}, u[1] = {10.0 * uniform(*rng)};
    double a[1];
    P::Acceleration(x, u, a);
    const double s = std::sin(x[0]), c = std::cos(x[0]), w2 = x[1] * x[1];
    const double lambda1 = P::kM * P::kL * (s * a[0] + c * w2);
    const double lambda2 = -P::kM * P::kG - P::kM * P::kL * (c * a[0] - s * w2);
    const double residual =
        P::kM * P::kL * P::kL / 3.0 * a[0] + P::kL * s * lambda1 - P::kL * c * lambda2 - u[0];
    worst = std::max(worst, std::fabs(residual));
  }
  return worst;
}

double DescriptorResidual(const ArmModel&, std::mt19937* rng) {
  using A = ArmModel;
  std::uniform_real_distribution<double> uniform(-3.0, 3.0);
  double worst = 0.0;
  for (int t = 0; t < 100; ++t) {
    const double x[4] = {uniform(*rng), uniform(*rng), uniform(*rng), uniform(*rng)};
    const double u[2] = {uniform(*rng), uniform(*rng)};
    double a[2], lambda[4];
    A::Acceleration(x, u, a);
    A::Multipliers(x, a, lambda);
    const double s1 = std::sin(x[0]), c1 = std::cos(x[0]);
    const double s2 = std::sin(x[1]), c2 = std::cos(x[1]);
    const double r1 =
        A::kJ1 * a[0] + A::kL1 * ((lambda[0] + lambda[2]) * s1 - (lambda[1] + lambda[3]) * c1) -
        u[0];
    const double r2 = A::kJ2 * a[1] + A::kL2 * (lambda[2] * s2 - lambda[3] * c2) - u[1];
    worst = std::max({worst, std::fabs(r1), std::fabs(r2)});
  }
  return worst;
}

template <class Model>
SelfCheckResult Check(int N) {
  SelfCheckResult result;
  std::mt19937 rng(12345);
  result.descriptor_residual = DescriptorResidual(Model(), &rng);

  HermiteSimpsonNlp<Model> nlp(N);
  Ipopt::Index n, m, nj, nh;
  Ipopt::TNLP::IndexStyleEnum style;
  nlp.get_nlp_info(n, m, nj, nh, style);
  std::vector<double> z(n), y(m);
  nlp.get_starting_point(n, true, z.data(), false, nullptr, nullptr, m, false, nullptr);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  for (double& v : z) v += 0.3 * uniform(rng);
  for (double& v : y) v = 10.0 * uniform(rng);
  const double sigma = 0.7;

  std::vector<Ipopt::Index> jr(nj), jc(nj), hr(nh), hc(nh);
  nlp.eval_jac_g(n, z.data(), true, m, nj, jr.data(), jc.data(), nullptr);
  nlp.eval_h(n, z.data(), true, sigma, m, y.data(), true, nh, hr.data(), hc.data(), nullptr);
  auto lagrangian = [&](const std::vector<double>& zz) {
    double f;
    std::vector<double> g(m);
    nlp.eval_f(n, zz.data(), true, f);
    nlp.eval_g(n, zz.data(), true, m, g.data());
    double sum = sigma * f;
    for (int i = 0; i < m; ++i) sum += y[i] * g[i];
    return sum;
  };
  auto gradient = [&](const std::vector<double>& zz) {
    std::vector<double> grad(n), jv(nj);
    nlp.eval_grad_f(n, zz.data(), true, grad.data());
    nlp.eval_jac_g(n, zz.data(), true, m, nj, nullptr, nullptr, jv.data());
    for (double& v : grad) v *= sigma;
    for (int e = 0; e < nj; ++e) grad[jc[e]] += jv[e] * y[jr[e]];
    return grad;
  };

  // Dense copies, so entries outside the sparsity patterns are checked too.
  std::vector<double> jv(nj), hv(nh), jac(static_cast<size_t>(m) * n, 0.0),
      hess(static_cast<size_t>(n) * n, 0.0);
  nlp.eval_jac_g(n, z.data(), true, m, nj, nullptr, nullptr, jv.data());
  nlp.eval_h(n, z.data(), true, sigma, m, y.data(), true, nh, nullptr, nullptr, hv.data());
  for (int e = 0; e < nj; ++e) jac[static_cast<size_t>(jr[e]) * n + jc[e]] += jv[e];
  for (int e = 0; e < nh; ++e) {
    hess[static_cast<size_t>(hr[e]) * n + hc[e]] += hv[e];
    if (hr[e] != hc[e]) hess[static_cast<size_t>(hc[e]) * n + hr[e]] += hv[e];
  }
  const std::vector<double> grad = gradient(z);
  for (int j = 0; j < n; ++j) {
    const double h = 1e-5 * std::max(1.0, std::fabs(z[j]));
    std::vector<double> zp = z, zm = z;
    zp[j] += h;
    zm[j] -= h;
    const double dl = (lagrangian(zp) - lagrangian(zm)) / (2.0 * h);
    result.gradient_error = std::max(result.gradient_error, RelativeError(dl, grad[j]));
    const std::vector<double> gp = gradient(zp), gm = gradient(zm);
    for (int i = 0; i < n; ++i)
      result.hessian_error =
          std::max(result.hessian_error,
                   RelativeError((gp[i] - gm[i]) / (2.0 * h), hess[static_cast<size_t>(i) * n + j]));
    std::vector<double> cp(m), cm(m);
    nlp.eval_g(n, zp.data(), true, m, cp.data());
    nlp.eval_g(n, zm.data(), true, m, cm.data());
    for (int i = 0; i < m; ++i)
      result.jacobian_error =
          std::max(result.jacobian_error,
                   RelativeError((cp[i] - cm[i]) / (2.0 * h), jac[static_cast<size_t>(i) * n + j]));
  }
  result.passed = result.descriptor_residual < kResidualTolerance &&
                  result.gradient_error < kDerivativeTolerance &&
                  result.jacobian_error < kDerivativeTolerance &&
                  result.hessian_error < kDerivativeTolerance;
  return result;
}

}  // namespace

SelfCheckResult SelfCheck(const std::string& name, int N) {
  std::string id = name;
  for (char& c : id) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (N < 1) throw std::invalid_argument("SelfCheck: N = " + std::to_string(N) + " < 1");
  if (id == "pd-2b") return Check<PendulumModel>(N);
  if (id == "mp-3b") return Check<ArmModel>(N);
  throw std::invalid_argument("SelfCheck: unknown problem id '" + id + "' (known: pd-2b, mp-3b)");
}

}  // namespace baselines
