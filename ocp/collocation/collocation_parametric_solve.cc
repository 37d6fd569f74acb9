#include "ocp/collocation/collocation_parametric_solve.h"

#include <cmath>
#include <random>
#include <string>

#include "common/input_error.h"
#include "ocp/collocation/collocation_constraints.h"
#include "ocp/collocation/collocation_solve.h"
#include "ocp/objective/hamiltonian.h"

namespace ocp {
namespace collocation {
namespace {

// Refuses what the NLP does not transcribe: design variables, and terminal constraints with an
// explicit t (their tf-derivative, an analytic function of (q, v), is non-zero at a generic
// point exactly when it is not identically zero).
void CheckTranscribable(const DesignSpace& space, const ParametricObjective& objective) {
  if (space.num_variables() > 0)
    throw common::InputError("solver.transcription",
                             "collocation does not transcribe design variables yet: use "
                             "transcription shooting");
  const Problem& p = objective.problem();
  const std::vector<TerminalConstraintTangent>& dt = objective.final_time_tangents();
  std::mt19937 rng(20261220);
  std::uniform_real_distribution<> generic(-1.0, 1.0);
  Eigen::VectorXd q(p.model->nq()), v(p.model->nq());
  for (int k = 0; k < q.size(); ++k) q[k] = generic(rng), v[k] = generic(rng);
  for (size_t k = 0; k < dt.size() && k < p.terminal_constraints.size(); ++k)
    if (dt[k].g && dt[k].g(q, v) != 0.0)
      throw common::InputError("constraint '" + p.terminal_constraints[k].name + "'",
                               "its expression uses t: with a free final time the collocation "
                               "transcription takes terminal constraints of the state alone");
}

Eigen::MatrixXd TerminalGradients(const Problem& problem, const dae::ConsistentState& xf) {
  const int nq = problem.model->nq();
  Eigen::MatrixXd w(problem.terminal_constraints.size(), 2 * nq);
  for (size_t k = 0; k < problem.terminal_constraints.size(); ++k) {
    Eigen::VectorXd g_q, g_v;
    problem.terminal_constraints[k].g(xf.q, xf.v, &g_q, &g_v);
    w.row(k) << g_q.transpose(), g_v.transpose();
  }
  return w;
}

// w + H(tf) = 0 (hamiltonian.h) with H from the adjoint of J + nu^T g on the output grid.
FreeTimeCondition CheckFreeTime(OcpObjective* o, const Solution& s, const Eigen::VectorXd& nu,
                                std::string* error) {
  const Problem& problem = o->problem();
  AdjointTrajectory lagrangian;
  if (!o->LagrangianAdjoint(
          s.coefficients,
          [&problem](const dae::ConsistentState& xf) { return TerminalGradients(problem, xf); },
          nu, s.trajectory.t, &lagrangian, error))
    return FreeTimeCondition();
  return MakeFreeTimeCondition(Hamiltonian(problem, s.trajectory, lagrangian), 0.0,
                               problem.final_time_weight, s.cost, problem.tf - problem.t0);
}

// The problem at z = [c, tf], the control simulated on its output grid, the constraints and
// the free-final-time condition.
void FinalSolve(const SolverOptions& options, ParametricObjective* objective,
                const Eigen::VectorXd& z,
                const std::function<std::vector<double>(const Problem&)>& output_times,
                SolverSummary* summary, ParametricSolution* out) {
  const int nc = objective->num_control_coefficients();
  out->z = z;
  out->tf = objective->FinalTime(z);
  out->variables = objective->Variables(z);
  Solution& sol = out->solution;
  double cost = 0.0;
  std::string message;
  sol.ok = objective->Evaluate(z, &cost, nullptr, &message);  // moves to z's problem
  out->problem = objective->problem();
  sol.problem = out->problem.name;
  sol.coefficients = z.head(nc);
  if (!sol.ok) {
    sol.message = message;
    return;
  }
  sol.ok = objective->Simulate(z, output_times(out->problem), &sol.trajectory, &sol.cost,
                               &out->gradient, &sol.adjoint, &sol.message);
  if (out->gradient.size() == z.size()) sol.gradient = out->gradient.head(nc);
  OcpObjective& final = objective->current();
  sol.terminal_cost = final.terminal_cost();
  sol.running_cost = final.running_cost();
  if (!sol.ok) return;
  if (!out->problem.terminal_constraints.empty())
    ApplyConstraintVerdict(options,
                           ConstraintReports(options, out->problem, summary->collocation,
                                             sol.coefficients, sol.trajectory),
                           summary);
  Eigen::VectorXd nu(summary->constraints.size());
  for (size_t k = 0; k < summary->constraints.size(); ++k) nu[k] = summary->constraints[k].multiplier;
  std::string error;
  out->free_time = CheckFreeTime(&final, sol, nu, &error);
  if (!out->free_time.computed) summary->message += "; the free-final-time check failed: " + error;
  sol.forward_stats = final.forward_stats();
  sol.backward_stats = final.backward_stats();
  sol.forward_seconds = final.forward_seconds();
  sol.backward_seconds = final.backward_seconds();
}

}  // namespace

void SolveParametricByCollocation(
    const SolverOptions& options, const ProblemFamily& family, const DesignSpace& space,
    double fixed_tf, const Eigen::VectorXd& initial_coefficients,
    const std::function<std::vector<double>(const Problem&)>& output_times,
    SolverSummary* summary, ParametricSolution* out) {
  ParametricObjective objective(&family, space, fixed_tf, options.integrator);
  CheckTranscribable(space, objective);
  const Problem start = objective.problem();  // at the start's tf
  Eigen::VectorXd c =
      initial_coefficients.size() ? initial_coefficients : start.InitialCoefficients();
  if (c.size() != objective.num_control_coefficients())
    throw common::InputError("initial coefficients",
                             "expected " + std::to_string(objective.num_control_coefficients()) +
                                 " values, got " + std::to_string(c.size()));
  FreeFinalTime free_tf;
  free_tf.free = space.free_final_time;
  free_tf.lower = space.tf_lower;
  free_tf.upper = space.tf_upper;
  CollocationReport report;
  MinimizeByCollocation(options, start, &c, summary, &report, free_tf);
  summary->collocation = report;
  *out = ParametricSolution();
  if (summary->termination_type == TerminationType::kInterrupted ||
      !std::isfinite(report.tf)) {
    out->solution.message = summary->message;
    return;
  }
  Eigen::VectorXd z(objective.num_parameters());
  z.head(c.size()) = c;
  if (space.free_final_time) z[c.size()] = report.tf;
  FinalSolve(options, &objective, z, output_times, summary, out);
  if (out->solution.ok)
    CompareCostate(out->solution.adjoint, out->problem.model->nq(), &summary->collocation);
}

}  // namespace collocation
}  // namespace ocp
