#include "ocp/solve.h"

#include <algorithm>

#include "dae/input_error.h"
#include "ocp/minimize.h"
#include "ocp/ocp_objective.h"

namespace ocp {

std::vector<double> DefaultOutputTimes(const Problem& problem) {
  const int n = problem.control.intervals;
  int points = 4 * n;
  while (points < 200) points += n;  // keep the nodes on the grid
  std::vector<double> t(points + 1);
  for (int i = 0; i <= points; ++i) t[i] = problem.t0 + (problem.tf - problem.t0) * i / points;
  t.back() = problem.tf;
  return t;
}

void Solve(const SolverOptions& options, const Problem& problem, SolverSummary* summary,
           Solution* solution) {
  problem.Validate();
  Solve(options, problem, DefaultOutputTimes(problem), Eigen::VectorXd(), summary, solution);
}

void Solve(const SolverOptions& options, const Problem& problem,
           const std::vector<double>& output_times, const Eigen::VectorXd& initial_coefficients,
           SolverSummary* summary, Solution* solution) {
  std::string error;
  if (!options.IsValid(&error)) throw dae::InputError("solver options", error);
  OcpObjective objective(problem, options.integrator);
  Eigen::VectorXd c =
      initial_coefficients.size() ? initial_coefficients : problem.InitialCoefficients();
  if (c.size() != objective.num_parameters())
    throw dae::InputError("initial coefficients",
                          "expected " + std::to_string(objective.num_parameters()) +
                              " values, got " + std::to_string(c.size()));
  Minimize(options, &objective, &c, summary);

  *solution = Solution();
  solution->problem = problem.name;
  solution->coefficients = c;
  solution->ok = objective.Simulate(c, output_times, &solution->trajectory, &solution->cost,
                                    &solution->gradient, &solution->adjoint, &solution->message);
  solution->terminal_cost = objective.terminal_cost();
  solution->running_cost = objective.running_cost();
  solution->forward_stats = objective.forward_stats();
  solution->backward_stats = objective.backward_stats();
  solution->forward_seconds = objective.forward_seconds();
  solution->backward_seconds = objective.backward_seconds();
}

}  // namespace ocp
