#include "ocp/constrained_solve.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>

#include "common/input_error.h"
#include "ocp/constrained_verdict.h"
#include "ocp/objective/constrained_control_problem.h"

namespace ocp {

namespace {

// Terminal equalities dependent on the constraint manifold (six coordinates of two links whose
// positions follow from two angles) are an input error naming them (exit 2), not reduced
// silently: which ones to keep is the file's choice (docs/constrained-control.md §6.5).
void RefuseDependentEqualities(const Problem& problem, ConstrainedControlProblem* p) {
  const std::vector<int> dependent = p->DependentTerminalEqualities();
  if (dependent.empty()) return;
  std::string names;
  for (int k : dependent)
    names += (names.empty() ? "'" : ", '") + problem.terminal_constraints[k].name + "'";
  throw common::InputError(
      "constraints", "the terminal equalities " + names +
                         " depend on the ones before them on the constraint manifold (at the "
                         "final state of the initial guess): impose an independent set, e.g. "
                         "one angle and one rate per degree of freedom");
}

// One report per constraint (ConstraintReports for terminal ones; here also the path and
// integral constraints): a path constraint's value is its largest grid value (the smallest
// with a lower bound alone), its multiplier the sum of its points' (or of its aggregates').
std::vector<ConstraintReport> Reports(const Problem& problem, ConstrainedControlProblem* p,
                                      const optim::MinimizerSummary& s, const Kkt& kkt,
                                      const Eigen::VectorXd& g) {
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
  for (size_t k = 0; k < problem.terminal_constraints.size(); ++k) {
    const TerminalConstraint& c = problem.terminal_constraints[k];
    add(c.name, "terminal", c.lower, c.upper)->value = g[k];
  }
  for (const PathConstraint& c : problem.path_constraints)
    add(c.name, "path", c.lower, c.upper)->value = std::isfinite(c.upper) ? -INFINITY : INFINITY;
  for (size_t j = 0; j < problem.integral_constraints.size(); ++j) {
    const IntegralConstraint& c = problem.integral_constraints[j];
    add(c.name, "integral", c.lower, c.upper)->value =
        g[p->first_integral_functional() + static_cast<int>(j)];
  }
  const int nt = p->num_terminal_functionals();
  const int np = static_cast<int>(problem.terminal_constraints.size());
  const int ni = np + static_cast<int>(problem.path_constraints.size());
  for (size_t i = 0; i < p->path_points().size(); ++i) {
    ConstraintReport& r = out[np + p->path_points()[i].constraint];
    const double v = g[nt + static_cast<int>(i)];
    r.value = std::isfinite(r.upper) ? std::max(r.value, v) : std::min(r.value, v);
    ++r.grid_points;
  }
  auto report_of = [&](int row) -> ConstraintReport& {
    const int f = p->functional_of_row(row);
    if (f >= p->first_aggregate_functional())
      return out[np + p->aggregates()[f - p->first_aggregate_functional()].constraint];
    if (f >= p->first_integral_functional()) return out[ni + f - p->first_integral_functional()];
    return f < nt ? out[f] : out[np + p->path_points()[f - nt].constraint];
  };
  for (const optim::ActiveConstraint& a : s.active)  // within the minimiser's tolerance
    if (a.index >= 0) report_of(a.index).active = true;
  for (int row = 0; row < kkt.multipliers.size(); ++row)
    report_of(row).multiplier += p->sign_of_row(row) * kkt.multipliers[row];
  return out;
}

}  // namespace

void SolveConstrained(const SolverOptions& options, const Problem& problem,
                      const std::vector<double>& output_times,
                      const Eigen::VectorXd& initial_coefficients, SolverSummary* summary,
                      Solution* solution) {
  const auto start = std::chrono::steady_clock::now();
  CheckConstrainedOptions(options);
  const Eigen::VectorXd c0 =
      initial_coefficients.size() ? initial_coefficients : problem.InitialCoefficients();
  ConstrainedControlProblem p(problem, options.integrator, c0);
  optim::MinimizerOptions mo = ConstrainedMinimizerOptions(options);
  {  // IPOPT's tolerance relative to the size of J at the start
    double j0 = 0.0;
    Eigen::VectorXd values;
    std::string why;
    if (p.Evaluate(c0, &j0, &values, &why)) {
      mo.cost_scale = std::max(1.0, std::abs(j0));
      RefuseDependentEqualities(problem, &p);
    }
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

  FillConstrainedSummary(options, p, s, kkt, summary);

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
  summary->iterations.push_back(LastIteration(s, *summary));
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
    // The functionals at the returned point (the final Simulate integrates the same control on
    // the output grid).
    double cost = 0.0;
    Eigen::VectorXd values;
    std::string why;
    if (p.Evaluate(s.b, &cost, &values, &why))
      summary->constraints = Reports(problem, &p, s, kkt, p.functional_values());
  }
  summary->total_time_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace ocp
