#include "ocp/constrained_parametric_solve.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>

#include "ocp/constrained_verdict.h"
#include "ocp/objective/constrained_parametric_problem.h"
#include "ocp/objective/hamiltonian.h"

namespace ocp {
namespace {

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

// The minimiser's options with the variables' scales of the metric and J's size at the start.
optim::MinimizerOptions ScaledOptions(const SolverOptions& options,
                                      ConstrainedParametricProblem* p, const Eigen::VectorXd& z0) {
  optim::MinimizerOptions mo = ConstrainedMinimizerOptions(options);
  double j0 = 0.0;
  Eigen::VectorXd values;
  std::string why;
  if (p->Evaluate(z0, &j0, &values, &why)) mo.cost_scale = std::max(1.0, std::abs(j0));
  // The metric is diagonal in tf and p; on c the Gram diagonal stands for the L2 metric of u
  // (as constrained_solve.cc).
  const ParametricObjective& objective = p->objective();
  const int n = p->num_variables(), nc = objective.num_control_coefficients();
  const ControlParameterization& param =
      p->objective().current().parameterization();
  mo.scale.resize(n);
  for (int k = 0; k < nc; ++k) {
    Eigen::VectorXd e = Eigen::VectorXd::Zero(nc);
    e[k] = 1.0;
    mo.scale[k] = 1.0 / std::sqrt(param.ApplyGram(e)[k]);
  }
  int k = nc;
  const DesignSpace& space = objective.space();
  if (space.free_final_time) mo.scale[k++] = space.tf_scale;
  for (int j = 0; j < space.num_variables(); ++j) mo.scale[k++] = space.scale[j];
  mo.ipopt_scale_variables = true;
  mo.optimality_tolerance = options.gradient_tolerance / std::sqrt(double(n));
  return mo;
}

// The functionals' gradients (g_q, g_v) at xf as rows (OcpObjective's callbacks).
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

// The free-final-time condition at the final solve's point (hamiltonian.h): the Lagrangian's
// adjoint on the output grid (one more recording and backward solve), H there, and the
// constraints' explicit t-dependence at tf weighted by their multipliers.
FreeTimeCondition CheckFreeTime(ConstrainedParametricProblem* p, const ParametricSolution& out,
                                const std::vector<ConstraintReport>& reports, std::string* error) {
  ParametricObjective& objective = p->objective();
  OcpObjective& o = objective.current();
  const Problem& problem = o.problem();
  Eigen::VectorXd nu(reports.size());
  for (size_t k = 0; k < reports.size(); ++k) nu[k] = reports[k].multiplier;
  AdjointTrajectory lagrangian;
  const std::vector<double>& times = out.solution.trajectory.t;
  const bool ok = o.LagrangianAdjoint(
      out.solution.coefficients,
      [&problem](const dae::ConsistentState& xf) { return TerminalGradients(problem, xf); }, nu,
      times, &lagrangian, error);
  objective.AddCounters();
  if (!ok) return FreeTimeCondition();
  double nu_dgdt = 0.0;
  const std::vector<TerminalConstraintTangent>& dt = objective.final_time_tangents();
  const dae::Trajectory& x = out.solution.trajectory;
  const Eigen::Index last = static_cast<Eigen::Index>(x.t.size()) - 1;
  for (size_t k = 0; k < dt.size() && k < reports.size(); ++k)
    if (dt[k].g) nu_dgdt += nu[k] * dt[k].g(x.q.col(last), x.v.col(last));
  return MakeFreeTimeCondition(Hamiltonian(problem, x, lagrangian), nu_dgdt,
                               problem.final_time_weight, out.solution.cost,
                               problem.tf - problem.t0);
}

// The final solve at the returned point z: the problem there, the solution on its output grid,
// the constraints' reports and, for a free tf, the condition.
void FinalSolve(ConstrainedParametricProblem* p, const Eigen::VectorXd& z,
                const optim::MinimizerSummary& s, const Kkt& kkt,
                const std::function<std::vector<double>(const Problem&)>& output_times,
                SolverSummary* summary, ParametricSolution* out) {
  ParametricObjective& objective = p->objective();
  out->z = z;
  out->tf = objective.FinalTime(z);
  out->variables = objective.Variables(z);
  Solution& sol = out->solution;
  const int nc = objective.num_control_coefficients();
  double cost = 0.0;
  std::string message;
  Eigen::VectorXd values;
  sol.ok = p->Evaluate(z, &cost, &values, &message);  // moves to z's problem, every functional
  out->problem = objective.problem();
  sol.problem = out->problem.name;
  sol.coefficients = z.head(nc);
  if (sol.ok)
    sol.ok = objective.Simulate(z, output_times(out->problem), &sol.trajectory, &sol.cost,
                                &out->gradient, &sol.adjoint, &sol.message);
  else
    sol.message = message;
  if (out->gradient.size() == z.size()) sol.gradient = out->gradient.head(nc);
  OcpObjective& final = objective.current();
  sol.terminal_cost = final.terminal_cost();
  sol.running_cost = final.running_cost();
  if (!sol.ok) return;
  std::vector<int> point_constraint;
  for (const ParametricPathFunctionals::Point& pt : p->path_functionals().points())
    point_constraint.push_back(pt.constraint);
  summary->constraints =
      ConstraintReports(out->problem, *p, s, kkt, p->functional_values(), point_constraint);
  if (objective.space().free_final_time && !p->path_functionals().empty()) {
    // The Lagrangian's adjoint would need the path points' and integrals' terms (a jump at
    // every active point): the pointwise condition is not checked then.
    summary->message += "; the free-final-time condition H(tf) is not checked with path or "
                        "integral constraints";
  } else if (objective.space().free_final_time) {
    std::string error;
    out->free_time = CheckFreeTime(p, *out, summary->constraints, &error);
    if (!out->free_time.computed) summary->message += "; the free-final-time check failed: " + error;
  }
  sol.forward_stats = final.forward_stats();
  sol.backward_stats = final.backward_stats();
  sol.forward_seconds = final.forward_seconds();
  sol.backward_seconds = final.backward_seconds();
}

}  // namespace

void SolveConstrainedParametric(
    const SolverOptions& options, const ProblemFamily& family, const DesignSpace& space,
    double fixed_tf, const Eigen::VectorXd& initial_coefficients,
    const std::function<std::vector<double>(const Problem&)>& output_times,
    SolverSummary* summary, ParametricSolution* out) {
  const auto start = std::chrono::steady_clock::now();
  CheckConstrainedOptions(options);
  ConstrainedParametricProblem p(&family, space, fixed_tf, options.integrator,
                                 initial_coefficients);
  const Eigen::VectorXd z0 = p.start();
  const optim::MinimizerOptions mo = ScaledOptions(options, &p, z0);
  const optim::MinimizerSummary s = optim::Minimize(&p, mo);
  const Kkt kkt = s.b.size() ? Stationarity(&p, s) : Kkt();
  FillConstrainedSummary(options, p, s, kkt, summary);
  *out = ParametricSolution();
  if (s.b.size() == 0) {
    out->solution.message = s.stop_reason;
    summary->total_time_seconds = Seconds(start);
    return;
  }
  summary->iterations.push_back(LastIteration(s, *summary));
  FinalSolve(&p, s.b, s, kkt, output_times, summary, out);
  summary->total_time_seconds = Seconds(start);
}

}  // namespace ocp
