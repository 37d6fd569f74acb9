#include "ocp/constrained_verdict.h"

#include <cmath>

#include <Eigen/QR>

#include "common/format_number.h"
#include "common/input_error.h"

namespace ocp {

void CheckConstrainedOptions(const SolverOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw common::InputError("solver options", error);
  if (!IsConstrainedMethod(options.method))
    throw common::InputError("solver options", std::string("method ") +
                                                   MethodName(options.method) +
                                                   " is not a constrained minimiser");
  if (options.method == Method::kIpopt && !optim::HaveIpopt())
    throw common::InputError("solver options",
                             "method ipopt: dmoc was built without IPOPT (pkg-config ipopt)");
}

optim::MinimizerOptions ConstrainedMinimizerOptions(const SolverOptions& options) {
  optim::MinimizerOptions o;
  o.method = options.method == Method::kIpopt ? optim::MinimizerMethod::kIpopt
                                              : optim::MinimizerMethod::kGradientProjection;
  o.max_iterations = options.max_iterations;
  o.constraint_tolerance = options.constraint_tolerance;
  o.optimality_tolerance = options.gradient_tolerance;
  o.verbose = options.log_to_stdout;
  return o;
}

Kkt Stationarity(ConstrainedOcp* p, const optim::MinimizerSummary& s) {
  Kkt k;
  const auto& info = p->constraints();
  std::vector<int> rows;
  for (size_t r = 0; r < info.size(); ++r) {
    bool active = info[r].equality;
    for (const optim::ActiveConstraint& a : s.active) active = active || a.index == int(r);
    if (active) rows.push_back(static_cast<int>(r));
  }
  double cost = 0.0;
  Eigen::VectorXd values, g;
  Eigen::MatrixXd jac;
  if (!p->Evaluate(s.b, &cost, &values, &k.error)) return k;
  p->Gradients(rows, &g, &jac);
  if (!p->gradient_error().empty()) {
    k.error = p->gradient_error();
    return k;
  }
  const Eigen::VectorXd lo = p->lower(), up = p->upper();
  Eigen::VectorXd free = Eigen::VectorXd::Ones(g.size());
  for (int i = 0; i < g.size(); ++i) {
    const double tol = 1e-12 * (1.0 + std::abs(s.b[i]));
    if ((s.b[i] - lo[i] <= tol && g[i] > 0.0) || (up[i] - s.b[i] <= tol && g[i] < 0.0))
      free[i] = 0.0;
  }
  const Eigen::VectorXd gf = g.cwiseProduct(free);
  Eigen::MatrixXd nf = jac.transpose();
  for (int c = 0; c < nf.cols(); ++c) nf.col(c) = nf.col(c).cwiseProduct(free);
  Eigen::VectorXd mu = Eigen::VectorXd::Zero(rows.size());
  if (!rows.empty()) mu = -nf.completeOrthogonalDecomposition().solve(gf);
  const Eigen::VectorXd r = gf + nf * mu;
  k.relative_norm = std::sqrt(std::max(0.0, r.dot(p->ApplyInverseGram(r)))) /
                    std::max(1.0, std::abs(cost));
  k.multipliers = Eigen::VectorXd::Zero(info.size());
  for (size_t i = 0; i < rows.size(); ++i) k.multipliers[rows[i]] = mu[i];
  return k;
}

TerminationType ConstrainedTermination(const optim::MinimizerSummary& s, const Kkt& kkt,
                                       const SolverOptions& options) {
  if (s.b.size() == 0) return TerminationType::kEvaluationFailure;
  if (s.max_violation > options.constraint_tolerance) return TerminationType::kInfeasible;
  return kkt.relative_norm <= options.gradient_tolerance ? TerminationType::kConverged
                                                         : TerminationType::kNoConvergence;
}

void FillConstrainedSummary(const SolverOptions& options, const ConstrainedOcp& p,
                            const optim::MinimizerSummary& s, const Kkt& kkt,
                            SolverSummary* summary) {
  *summary = SolverSummary();
  summary->method = options.method;
  summary->termination_type = ConstrainedTermination(s, kkt, options);
  summary->message = s.stop_reason + "; relative stationarity norm of the Lagrangian " +
                     common::FormatShort(kkt.relative_norm, 3) + ", largest violation " +
                     common::FormatShort(s.max_violation, 3);
  if (!kkt.error.empty()) summary->message += " (" + kkt.error + ")";
  summary->num_parameters = p.num_variables();
  summary->bounded = (p.lower().array() > -INFINITY).any() || (p.upper().array() < INFINITY).any();
  summary->num_iterations = s.iterations;
  summary->forward_solves = p.analyses();
  summary->backward_solves = p.adjoint_solves();
  summary->num_evaluations = p.analyses();
  summary->final_cost = s.b.size() ? s.cost : NAN;
  summary->final_relative_gradient_norm = kkt.relative_norm;
  summary->final_gradient_norm = kkt.relative_norm * std::max(1.0, std::abs(s.cost));
  summary->max_constraint_violation = s.max_violation;
}

IterationRecord LastIteration(const optim::MinimizerSummary& s, const SolverSummary& summary) {
  IterationRecord last;
  last.iteration = s.iterations;
  last.cost = s.cost;
  last.gradient_norm = summary.final_gradient_norm;
  last.relative_gradient_norm = summary.final_relative_gradient_norm;
  last.forward_solves = summary.forward_solves;
  last.backward_solves = summary.backward_solves;
  last.cumulative_time_seconds = s.wall_seconds;
  return last;
}

std::vector<ConstraintReport> ConstraintReports(const Problem& problem, const ConstrainedOcp& p,
                                                const optim::MinimizerSummary& s, const Kkt& kkt,
                                                const Eigen::VectorXd& g,
                                                const std::vector<int>& point_constraint) {
  std::vector<ConstraintReport> out;
  auto add = [&](const std::string& name, const char* kind, double lower, double upper) {
    ConstraintReport r;
    r.name = name;
    r.kind = kind;
    r.lower = lower;
    r.upper = upper;
    r.active = lower == upper;
    out.push_back(r);
    return &out.back();
  };
  const int nt = static_cast<int>(problem.terminal_constraints.size());
  const int np = static_cast<int>(point_constraint.size());
  const int npc = static_cast<int>(problem.path_constraints.size());
  for (int k = 0; k < nt; ++k) {
    const TerminalConstraint& c = problem.terminal_constraints[k];
    add(c.name, "terminal", c.lower, c.upper)->value = g[k];
  }
  for (const PathConstraint& c : problem.path_constraints)
    add(c.name, "path", c.lower, c.upper)->value = std::isfinite(c.upper) ? -INFINITY : INFINITY;
  for (int i = 0; i < np; ++i) {
    ConstraintReport& r = out[nt + point_constraint[i]];
    const double v = g[nt + i];
    r.value = std::isfinite(r.upper) ? std::max(r.value, v) : std::min(r.value, v);
    ++r.grid_points;
  }
  for (size_t j = 0; j < problem.integral_constraints.size(); ++j) {
    const IntegralConstraint& c = problem.integral_constraints[j];
    add(c.name, "integral", c.lower, c.upper)->value = g[nt + np + static_cast<int>(j)];
  }
  auto report_of = [&](int row) -> ConstraintReport& {
    const int f = p.functional_of_row(row);
    if (f < nt) return out[f];
    if (f < nt + np) return out[nt + point_constraint[f - nt]];
    return out[nt + npc + (f - nt - np)];
  };
  for (const optim::ActiveConstraint& a : s.active)  // within the minimiser's tolerance
    if (a.index >= 0) report_of(a.index).active = true;
  for (int row = 0; row < kkt.multipliers.size(); ++row)
    report_of(row).multiplier += p.sign_of_row(row) * kkt.multipliers[row];
  return out;
}

}  // namespace ocp
