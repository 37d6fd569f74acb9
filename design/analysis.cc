#include "design/analysis.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

namespace design {

AssemblyError::AssemblyError(double alpha, const std::string& constraint, const std::string& what)
    : std::runtime_error(fmt::format("cannot assemble at alpha = {:.6g}: {} ({})", alpha, what,
                                     constraint)),
      alpha_(alpha),
      constraint_(constraint) {}

namespace {

Eigen::VectorXd Residuals(const MechanismData<double>& m, const Eigen::VectorXd& q,
                          const Eigen::VectorXd& v, const Eigen::VectorXd& a,
                          const Eigen::VectorXd& lambda, double alpha, const InputRates& rates) {
  Eigen::VectorXd r;
  StateResiduals<double, double>(m, q, v, a, lambda, alpha, rates, &r);
  return r;
}

// A length scale of the mechanism (largest joint or point offset, at least 1e-3) for the
// relative position tolerance.
double SizeOf(const MechanismData<double>& m) {
  double size = 1e-3;
  for (const auto& j : m.joints) size = std::max({size, j.s_i.norm(), j.s_j.norm()});
  return size;
}

}  // namespace

Eigen::MatrixXd PositionJacobian(const MechanismData<double>& m, const Eigen::VectorXd& q,
                                 double alpha) {
  const int n = m.nq();
  Vector<Dual> qd = q.cast<Dual>();
  const Vector<Dual> zero = Vector<Dual>::Zero(n);
  Eigen::MatrixXd jac(n, n);
  Vector<Dual> r;
  for (int k = 0; k < n; ++k) {
    qd[k].d = 1.0;
    StateResiduals<Dual, double>(m, qd, zero, zero, zero, alpha, InputRates{}, &r);
    qd[k].d = 0.0;
    for (int i = 0; i < n; ++i) jac(i, k) = r[i].d;
  }
  return jac;
}

std::string ConstraintOfRow(const MechanismData<double>& m, int row) {
  const int joint_rows = 2 * static_cast<int>(m.joints.size());
  if (row < joint_rows) return "joint '" + m.joints[row / 2].name + "'";
  return "driver '" + m.drivers[row - joint_rows].name + "'";
}

std::string ConstraintRowName(const MechanismData<double>& m, int row) {
  const int joint_rows = 2 * static_cast<int>(m.joints.size());
  if (row < joint_rows) return m.joints[row / 2].name + (row % 2 == 0 ? ".fx" : ".fy");
  return m.drivers[row - joint_rows].name + ".torque";
}

std::vector<std::string> CoordinateNames(const MechanismData<double>& m) {
  std::vector<std::string> names;
  for (const auto& b : m.bodies)
    for (const char* c : {".x", ".y", ".theta"}) names.push_back(b.name + c);
  return names;
}

std::vector<std::string> MultiplierNames(const MechanismData<double>& m) {
  std::vector<std::string> names;
  for (int row = 0; row < m.nlambda(); ++row) names.push_back(ConstraintRowName(m, row));
  return names;
}

namespace {

// Newton on the position equations from q (in place); returns the iterations. Throws
// AssemblyError when it does not converge or Phi_q is singular.
int Assemble(const MechanismData<double>& m, double alpha, const AnalysisOptions& options,
             double tolerance, Eigen::VectorXd* q, GridState* state) {
  const int n = m.nq();
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(n);
  for (int it = 0;; ++it) {
    const Eigen::VectorXd r = Residuals(m, *q, zero, zero, zero, alpha, InputRates{});
    const Eigen::VectorXd phi = r.head(n);
    Eigen::Index worst = 0;
    const double residual = phi.cwiseAbs().maxCoeff(&worst);
    if (!std::isfinite(residual))
      throw AssemblyError(alpha, ConstraintOfRow(m, static_cast<int>(worst)), "non-finite residual");
    state->phi_q = PositionJacobian(m, *q, alpha);
    state->lu.compute(state->phi_q);
    const Eigen::VectorXd u = state->lu.matrixLU().diagonal().cwiseAbs();
    const double scale = std::max(1.0, state->phi_q.cwiseAbs().maxCoeff());
    if (u.minCoeff() < 1e-12 * scale) {
      throw AssemblyError(alpha, ConstraintOfRow(m, static_cast<int>(worst)),
                          "Phi_q is singular (lock-up or a branch limit)");
    }
    if (residual <= tolerance) return it;
    if (it >= options.max_newton_iterations)
      throw AssemblyError(alpha, ConstraintOfRow(m, static_cast<int>(worst)),
                          fmt::format("Newton did not converge (residual {:.3g})", residual));
    Eigen::VectorXd step = state->lu.solve(phi);
    double largest_angle = 0.0;
    for (int k = 2; k < n; k += 3) largest_angle = std::max(largest_angle, std::abs(step[k]));
    if (largest_angle > options.max_newton_step) step *= options.max_newton_step / largest_angle;
    *q -= step;
  }
}

}  // namespace

MechanismAnalysis AnalyseMechanism(const MechanismData<double>& m, const std::vector<double>& alphas,
                                   const InputRates& rates, const AnalysisOptions& options,
                                   const Eigen::VectorXd& q_start) {
  const int n = m.nq();
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(n);
  const double tolerance = options.position_tolerance * SizeOf(m);
  MechanismAnalysis result;
  result.points.resize(alphas.size());
  Eigen::VectorXd q = q_start;
  if (q.size() != n) {
    q.resize(n);
    for (size_t k = 0; k < m.bodies.size(); ++k) q.segment<3>(3 * k) = m.bodies[k].guess;
  }
  for (size_t j = 0; j < alphas.size(); ++j) {
    GridState& s = result.points[j];
    s.alpha = alphas[j];
    if (j > 0) {
      // Predictor along the previous point's tangent dq/dalpha = q' / alpha'.
      const GridState& prev = result.points[j - 1];
      const double rate = rates.alpha_rate != 0.0 ? rates.alpha_rate : 1.0;
      q = prev.q + prev.v * ((alphas[j] - prev.alpha) / rate);
    }
    result.newton_iterations += Assemble(m, s.alpha, options, tolerance, &q, &s);
    s.q = q;
    // Each equation is linear in its unknown: the residual at zero is minus the right-hand side.
    Eigen::VectorXd r = Residuals(m, q, zero, zero, zero, s.alpha, rates);
    s.v = s.lu.solve(-r.segment(n, n));
    r = Residuals(m, q, s.v, zero, zero, s.alpha, rates);
    s.a = s.lu.solve(-r.segment(2 * n, n));
    r = Residuals(m, q, s.v, s.a, zero, s.alpha, rates);
    // force residual at lambda = 0 is M q'' - f; Phi_q^T lambda = that.
    s.lambda = s.lu.transpose().solve(r.segment(3 * n, n));
  }
  return result;
}

}  // namespace design
