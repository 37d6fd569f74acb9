#include "ocp/solve_parametric.h"

#include <algorithm>
#include <cmath>

#include "common/input_error.h"
#include "ocp/collocation/collocation_parametric_solve.h"
#include "ocp/constrained_parametric_solve.h"
#include "ocp/minimizers/minimize.h"
#include "ocp/objective/hamiltonian.h"

namespace ocp {

void SolveParametric(const SolverOptions& options, const ProblemFamily& family,
                     const DesignSpace& space, double fixed_tf,
                     const Eigen::VectorXd& initial_coefficients,
                     const std::function<std::vector<double>(const Problem&)>& output_times,
                     SolverSummary* summary, ParametricSolution* out) {
  std::string error;
  if (!options.IsValid(&error)) throw common::InputError("solver options", error);
  if (options.transcription != Transcription::kCollocation && options.method != Method::kLbfgs &&
      !IsConstrainedMethod(options.method))
    throw common::InputError("solver.method",
                             "a problem with design variables or a free final time is solved "
                             "with lbfgs (its bounds are box bounds), ipopt or "
                             "gradient_projection, got '" +
                                 std::string(MethodName(options.method)) + "'");
  if (options.transcription == Transcription::kCollocation) {
    collocation::SolveParametricByCollocation(options, family, space, fixed_tf,
                                              initial_coefficients, output_times, summary, out);
    return;
  }
  if (IsConstrainedMethod(options.method)) {
    SolveConstrainedParametric(options, family, space, fixed_tf, initial_coefficients,
                               output_times, summary, out);
    return;
  }
  ParametricObjective objective(&family, space, fixed_tf, options.integrator);
  if (!objective.problem().terminal_constraints.empty())
    throw common::InputError("solver.method",
                             "lbfgs cannot impose constraints: use ipopt or gradient_projection");
  Eigen::VectorXd z = objective.Start();
  const int nc = objective.num_control_coefficients();
  if (initial_coefficients.size()) {
    if (initial_coefficients.size() != nc)
      throw common::InputError("initial coefficients", "expected " + std::to_string(nc) +
                                                           " values, got " +
                                                           std::to_string(initial_coefficients.size()));
    z.head(nc) = initial_coefficients;
  }
  Minimize(options, &objective, &z, summary);

  *out = ParametricSolution();
  out->z = z;
  out->tf = objective.FinalTime(z);
  out->variables = objective.Variables(z);
  Solution& s = out->solution;
  // Moves the objective to the optimum's problem before its output grid is asked for.
  std::string message;
  double cost = 0.0;
  s.ok = objective.Evaluate(z, &cost, nullptr, &message);
  out->problem = objective.problem();
  s.problem = out->problem.name;
  s.coefficients = z.head(nc);
  if (s.ok)
    s.ok = objective.Simulate(z, output_times(out->problem), &s.trajectory, &s.cost,
                              &out->gradient, &s.adjoint, &s.message);
  else
    s.message = message;
  if (out->gradient.size() == z.size()) s.gradient = out->gradient.head(nc);
  OcpObjective& final = objective.current();
  s.terminal_cost = final.terminal_cost();
  s.running_cost = final.running_cost();
  s.forward_stats = final.forward_stats();
  s.backward_stats = final.backward_stats();
  s.forward_seconds = final.forward_seconds();
  s.backward_seconds = final.backward_seconds();
  if (s.ok && space.free_final_time) {
    const Problem& p = out->problem;
    out->free_time = MakeFreeTimeCondition(Hamiltonian(p, s.trajectory, s.adjoint), 0.0,
                                           p.final_time_weight, s.cost, p.tf - p.t0);
  }
}

FreeTimeCondition MakeFreeTimeCondition(const Eigen::VectorXd& hamiltonian, double nu_dgdt,
                                        double final_time_weight, double cost, double horizon) {
  FreeTimeCondition c;
  if (hamiltonian.size() == 0) return c;
  const double scale = horizon / std::max(1.0, std::abs(cost));
  c.computed = true;
  c.hamiltonian_tf = hamiltonian[hamiltonian.size() - 1];
  c.residual = final_time_weight + nu_dgdt + c.hamiltonian_tf;
  c.relative = std::abs(c.residual) * scale;
  c.relative_spread = (hamiltonian.array() - c.hamiltonian_tf).abs().maxCoeff() * scale;
  return c;
}

}  // namespace ocp
