#include "ocp/constrained_solve.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>

#include "ocp/constrained_verdict.h"
#include "ocp/objective/constrained_control_problem.h"

namespace ocp {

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
    dae::ForwardIntegrator& f = objective.integrator();
    const dae::ConsistentState& xf = f.segment_end_state(f.num_segments() - 1);
    Eigen::VectorXd g(problem.terminal_constraints.size());
    for (size_t k = 0; k < problem.terminal_constraints.size(); ++k)
      g[k] = problem.terminal_constraints[k].g(xf.q, xf.v, nullptr, nullptr);
    summary->constraints = ConstraintReports(problem, p, s, kkt, g);
  }
  summary->total_time_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace ocp
