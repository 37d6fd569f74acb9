#include "ocp/objective/point_functional.h"

#include <algorithm>
#include <cmath>

namespace ocp {

namespace {

// g_lambda . d lambda / d x_j for every j, x one of (q, v, u), by central differences.
Eigen::VectorXd LambdaPart(AugmentedSystem* augmented, const Eigen::VectorXd& q,
                           const Eigen::VectorXd& v, const Eigen::VectorXd& u, int which,
                           const Eigen::VectorXd& g_lambda, double step) {
  const Eigen::VectorXd& x = which == 0 ? q : which == 1 ? v : u;
  Eigen::VectorXd out = Eigen::VectorXd::Zero(x.size());
  if (g_lambda.size() == 0 || g_lambda.isZero(0.0)) return out;
  Eigen::VectorXd lp, lm;
  for (int j = 0; j < x.size(); ++j) {
    const double s = step * std::max(1.0, std::abs(x[j]));
    Eigen::VectorXd xp = x, xm = x;
    xp[j] += s;
    xm[j] -= s;
    augmented->Solve(which == 0 ? xp : q, which == 1 ? xp : v, which == 2 ? xp : u, &lp, nullptr);
    augmented->Solve(which == 0 ? xm : q, which == 1 ? xm : v, which == 2 ? xm : u, &lm, nullptr);
    out[j] = g_lambda.dot(lp - lm) / (2.0 * s);
  }
  return out;
}

}  // namespace

double EvaluatePointFunction(const PointFunction& g, AugmentedSystem* augmented, double t,
                             const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                             const Eigen::VectorXd& u, PointGradient* gradient, double step) {
  Eigen::VectorXd lambda;
  augmented->Solve(q, v, u, &lambda, nullptr);
  if (!gradient) return g(t, q, v, lambda, u, nullptr, nullptr, nullptr, nullptr);
  Eigen::VectorXd g_q, g_v, g_l, g_u;
  const double value = g(t, q, v, lambda, u, &g_q, &g_v, &g_l, &g_u);
  gradient->h_q = g_q + LambdaPart(augmented, q, v, u, 0, g_l, step);
  gradient->h_v = g_v + LambdaPart(augmented, q, v, u, 1, g_l, step);
  gradient->h_u = g_u + LambdaPart(augmented, q, v, u, 2, g_l, step);
  return value;
}

}  // namespace ocp
