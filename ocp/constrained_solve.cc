#include "ocp/constrained_solve.h"

#include <chrono>
#include <cmath>

#include <Eigen/QR>

#include "common/format_number.h"
#include "common/input_error.h"
#include "ocp/objective/constrained_control_problem.h"
#include "optim/constrained_minimizer.h"

namespace ocp {

namespace {

optim::MinimizerOptions ConstrainedOptions(const SolverOptions& options) {
  optim::MinimizerOptions o;
  o.method = options.method == Method::kIpopt ? optim::MinimizerMethod::kIpopt
                                              : optim::MinimizerMethod::kGradientProjection;
  o.max_iterations = options.max_iterations;
  o.constraint_tolerance = options.constraint_tolerance;
  o.optimality_tolerance = options.gradient_tolerance;
  o.verbose = options.log_to_stdout;
  return o;
}

// The first-order optimality of the returned point in the control's metric, whatever the
// minimiser's own test: r = g_F + N_F^T mu with the least-squares multipliers mu of the
// equalities and the active inequality rows (F: the variables not at a bound), measured as the
// relative stationarity norm of ocp::MinimizerOptions::gradient_tolerance,
// ||G^-1 r||_G / max(1, |J|). One Gradients call (a forward and 1 + m backward solves).
struct Kkt {
  double relative_norm = NAN;
  Eigen::VectorXd multipliers;  // one per row (0 for inactive rows)
  std::string error;
};

Kkt Stationarity(ConstrainedControlProblem* p, const optim::MinimizerSummary& s) {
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
  k.relative_norm =
      std::sqrt(std::max(0.0, r.dot(p->objective().ApplyInverseGram(r)))) /
      std::max(1.0, std::abs(cost));
  k.multipliers = Eigen::VectorXd::Zero(info.size());
  for (size_t i = 0; i < rows.size(); ++i) k.multipliers[rows[i]] = mu[i];
  return k;
}

// The termination of the constrained solve (see the header): feasibility within
// constraint_tolerance and our own stationarity test decide, not the minimiser's status.
TerminationType Termination(const optim::MinimizerSummary& s, const Kkt& kkt,
                            const SolverOptions& options) {
  if (s.b.size() == 0) return TerminationType::kEvaluationFailure;
  if (s.max_violation > options.constraint_tolerance) return TerminationType::kInfeasible;
  return kkt.relative_norm <= options.gradient_tolerance ? TerminationType::kConverged
                                                         : TerminationType::kNoConvergence;
}

// One report per functional: its value at the final solve, its bounds, the multiplier of g
// (the rows' multipliers with their signs: psi_r = sign_r (g - bound_r)); active: an equality
// or a row the minimiser counts as active.
std::vector<ConstraintReport> Reports(const Problem& problem, ConstrainedControlProblem* p,
                                      const optim::MinimizerSummary& s, const Kkt& kkt,
                                      const Eigen::VectorXd& g) {
  std::vector<ConstraintReport> out;
  for (const TerminalConstraint& c : problem.terminal_constraints) {
    ConstraintReport r;
    r.name = c.name;
    r.kind = "terminal";
    r.lower = c.lower;
    r.upper = c.upper;
    r.value = g[out.size()];
    r.active = c.equality();
    out.push_back(r);
  }
  for (const optim::ActiveConstraint& a : s.active)  // within the minimiser's tolerance
    if (a.index >= 0) out[p->functional_of_row(a.index)].active = true;
  for (int row = 0; row < kkt.multipliers.size(); ++row)
    out[p->functional_of_row(row)].multiplier += p->sign_of_row(row) * kkt.multipliers[row];
  return out;
}

}  // namespace

void SolveConstrained(const SolverOptions& options, const Problem& problem,
                      const std::vector<double>& output_times,
                      const Eigen::VectorXd& initial_coefficients, SolverSummary* summary,
                      Solution* solution) {
  const auto start = std::chrono::steady_clock::now();
  std::string error;
  if (!options.IsValid(&error)) throw common::InputError("solver options", error);
  if (!IsConstrainedMethod(options.method))
    throw common::InputError("solver options", std::string("method ") +
                                                   MethodName(options.method) +
                                                   " is not a constrained minimiser");
  if (options.method == Method::kIpopt && !optim::HaveIpopt())
    throw common::InputError("solver options",
                             "method ipopt: dmoc was built without IPOPT (pkg-config ipopt)");
  const Eigen::VectorXd c0 =
      initial_coefficients.size() ? initial_coefficients : problem.InitialCoefficients();
  ConstrainedControlProblem p(problem, options.integrator, c0);
  optim::MinimizerOptions mo = ConstrainedOptions(options);
  {  // IPOPT's tolerance relative to the size of J at the start
    double j0 = 0.0;
    Eigen::VectorXd values;
    std::string why;
    if (p.Evaluate(c0, &j0, &values, &why)) mo.cost_scale = std::max(1.0, std::abs(j0));
  }
  // Variables scaled by the square roots of the Gram matrix's diagonal: the Euclidean metric
  // of the scaled variables approximates the control's L2 metric, in which gradient_tolerance
  // is defined (and the same for every control grid).
  const ControlParameterization& param = p.objective().parameterization();
  mo.scale.resize(p.num_variables());
  for (int k = 0; k < p.num_variables(); ++k) {
    Eigen::VectorXd e = Eigen::VectorXd::Zero(p.num_variables());
    e[k] = 1.0;
    mo.scale[k] = 1.0 / std::sqrt(param.ApplyGram(e)[k]);
  }
  mo.ipopt_scale_variables = true;
  // IPOPT's tol bounds the largest scaled component, ours the Euclidean norm.
  mo.optimality_tolerance = options.gradient_tolerance / std::sqrt(double(p.num_variables()));
  const optim::MinimizerSummary s = optim::Minimize(&p, mo);
  const Kkt kkt = s.b.size() ? Stationarity(&p, s) : Kkt();

  *summary = SolverSummary();
  summary->method = options.method;
  summary->termination_type = Termination(s, kkt, options);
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

  *solution = Solution();
  solution->problem = problem.name;
  if (s.b.size() == 0) {
    solution->message = s.stop_reason;
    summary->total_time_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return;
  }
  // The optimiser's iterations are its own (IPOPT's, the gradient projection's): the log holds
  // the returned point only.
  IterationRecord last;
  last.iteration = s.iterations;
  last.cost = s.cost;
  last.gradient_norm = summary->final_gradient_norm;
  last.relative_gradient_norm = summary->final_relative_gradient_norm;
  last.forward_solves = summary->forward_solves;
  last.backward_solves = summary->backward_solves;
  last.cumulative_time_seconds = s.wall_seconds;
  summary->iterations.push_back(last);
  OcpObjective& objective = p.objective();
  solution->coefficients = s.b;
  solution->ok = objective.Simulate(s.b, output_times, &solution->trajectory, &solution->cost,
                                    &solution->gradient, &solution->adjoint, &solution->message);
  solution->terminal_cost = objective.terminal_cost();
  solution->running_cost = objective.running_cost();
  solution->forward_stats = objective.forward_stats();
  solution->backward_stats = objective.backward_stats();
  solution->forward_seconds = objective.forward_seconds();
  solution->backward_seconds = objective.backward_seconds();
  if (solution->ok) {
    dae::ForwardIntegrator& f = objective.integrator();
    const dae::ConsistentState& xf = f.segment_end_state(f.num_segments() - 1);
    Eigen::VectorXd g(problem.terminal_constraints.size());
    for (size_t k = 0; k < problem.terminal_constraints.size(); ++k)
      g[k] = problem.terminal_constraints[k].g(xf.q, xf.v, nullptr, nullptr);
    summary->constraints = Reports(problem, &p, s, kkt, g);
  }
  summary->total_time_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace ocp
