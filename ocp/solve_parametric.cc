#include "ocp/solve_parametric.h"

#include "common/input_error.h"
#include "ocp/minimizers/minimize.h"

namespace ocp {

void SolveParametric(const SolverOptions& options, const ProblemFamily& family,
                     const DesignSpace& space, double fixed_tf,
                     const Eigen::VectorXd& initial_coefficients,
                     const std::function<std::vector<double>(const Problem&)>& output_times,
                     SolverSummary* summary, ParametricSolution* out) {
  std::string error;
  if (!options.IsValid(&error)) throw common::InputError("solver options", error);
  if (options.method != Method::kLbfgs)
    throw common::InputError("solver.method",
                             "a problem with design variables or a free final time is solved "
                             "with lbfgs (its bounds are box bounds), got '" +
                                 std::string(MethodName(options.method)) + "'");
  if (options.transcription != Transcription::kShooting)
    throw common::InputError("solver.transcription",
                             "a problem with design variables or a free final time is solved by "
                             "shooting; collocation does not transcribe them yet");
  ParametricObjective objective(&family, space, fixed_tf, options.integrator);
  if (!objective.problem().terminal_constraints.empty())
    throw common::InputError("constraints",
                             "hard constraints together with design variables or a free final "
                             "time are not implemented yet (docs/free-time-and-codesign.md)");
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
}

}  // namespace ocp
