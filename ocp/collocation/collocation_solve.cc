#include "ocp/collocation/collocation_solve.h"

#include <chrono>
#include <cmath>
#include <cstdio>

#include "common/deadline.h"
#include "dae/forward_integrator.h"
#include "ocp/collocation/collocation_nlp.h"
#include "ocp/collocation/ipopt_sparse_solver.h"
#include "ocp/collocation/radau_iia.h"

namespace ocp {
namespace collocation {

namespace {

// The starting point: the forward simulation of c at the stage times (mu = 0); where it fails,
// the initial state held constant.
Eigen::VectorXd StartingPoint(const Problem& problem, const CollocationNlp& nlp,
                              const dae::ConsistentState& x0, const Eigen::VectorXd& c,
                              dae::ForwardIntegrator* forward, std::string* how) {
  const ControlParameterization p = problem.MakeParameterization();
  ParameterizedControl control(p, c);
  dae::Trajectory trajectory;
  const dae::IntegrationResult r =
      forward->Solve(x0, problem.tf, control, nlp.mesh().StageTimes(), nullptr, &trajectory);
  const int n = nlp.num_points();
  if (r.status == dae::IntegrationStatus::kSuccess &&
      static_cast<int>(trajectory.t.size()) == n) {
    *how = "the forward simulation of the initial control";
    return nlp.Pack(trajectory.q, trajectory.v, trajectory.lambda, c);
  }
  *how = "the initial state held constant (the simulation of the initial control failed: " +
         r.message + ")";
  return nlp.Pack(x0.q.replicate(1, n), x0.v.replicate(1, n), x0.lambda.replicate(1, n), c);
}

TerminationType Termination(const IpoptOutcome& out) {
  if (out.converged) return TerminationType::kConverged;
  if (out.time_limit) return TerminationType::kTimeLimit;
  if (out.iteration_limit) return TerminationType::kNoConvergence;
  return out.x.size() ? TerminationType::kNoProgress : TerminationType::kEvaluationFailure;
}

void PrintIteration(const IpoptIteration& it) {
  if (it.iteration == 0)
    std::printf("%5s %18s %10s %10s %9s %9s %9s\n", "iter", "J (NLP)", "inf_pr", "inf_du",
                "mu", "alpha", "time");
  std::printf("%5d %18.10e %10.3e %10.3e %9.2e %9.2e %9.3f\n", it.iteration, it.objective,
              it.primal_infeasibility, it.dual_infeasibility, it.barrier, it.step, it.seconds);
  std::fflush(stdout);
}

}  // namespace

void CostateEstimate(const CollocationNlp& nlp, const Eigen::VectorXd& y,
                     CollocationReport* report) {
  const int nq = nlp.v_index(0) - nlp.q_index(0);
  const int k = nlp.mesh().size();
  report->node_times.resize(k);
  report->costate_q.resize(nq, k);
  report->costate_v.resize(nq, k);
  for (int i = 0; i < k; ++i) {
    const int point = 3 * i + 2;
    const double weight = nlp.mesh().interval(i).h * Radau().b[2];
    report->node_times[i] = nlp.mesh().StageTime(i, 2);
    report->costate_q.col(i) = y.segment(nlp.row_index(point), nq) / weight;
    report->costate_v.col(i) = y.segment(nlp.row_index(point) + nq, nq) / weight;
  }
}

void CompareCostate(const AdjointTrajectory& adjoint, int nq, CollocationReport* report) {
  double diff = 0.0, scale = 0.0;
  int compared = 0;
  size_t k = 0;
  for (size_t i = 0; i < report->node_times.size(); ++i) {
    const double t = report->node_times[i];
    while (k < adjoint.t.size() && adjoint.t[k] < t - 1e-12) ++k;
    if (k == adjoint.t.size() || std::abs(adjoint.t[k] - t) > 1e-12) continue;
    const Eigen::VectorXd a = adjoint.a.col(k);
    diff = std::max(diff, (report->costate_q.col(i) - a.head(nq)).cwiseAbs().maxCoeff());
    diff = std::max(diff, (report->costate_v.col(i) - a.segment(nq, nq)).cwiseAbs().maxCoeff());
    scale = std::max(scale, a.head(2 * nq).cwiseAbs().maxCoeff());
    ++compared;
  }
  if (compared > 0 && scale > 0.0) report->costate_difference = diff / scale;
}

void MinimizeByCollocation(const SolverOptions& options, const Problem& problem, Eigen::VectorXd* c,
                           SolverSummary* summary, CollocationReport* report) {
  const auto start = common::Now();
  *summary = SolverSummary();
  *report = CollocationReport();
  report->used = true;
  summary->num_parameters = static_cast<int>(c->size());
  const ControlParameterization p = problem.MakeParameterization();
  dae::ForwardIntegrator forward(*problem.model, options.integrator);
  const ParameterizedControl control(p, *c);
  const dae::ConsistentState x0 = forward.MakeConsistent(
      problem.t0, problem.InitialPositions(), problem.InitialVelocities(), control,
      problem.held_q, problem.held_v, problem.max_initial_correction);

  CollocationNlp nlp(problem, CollocationMesh::Uniform(p, options.collocation.subintervals), x0);
  nlp.set_starting_point(StartingPoint(problem, nlp, x0, *c, &forward, &report->start));
  report->mesh_intervals = nlp.mesh().size();
  report->variables = nlp.num_variables();
  report->constraints = nlp.num_constraints();
  report->jacobian_nonzeros = static_cast<long>(nlp.JacobianRows().size());
  report->hessian_nonzeros = static_cast<long>(nlp.HessianRows().size());
  Eigen::VectorXd xl, xu, gl, gu;
  nlp.Bounds(&xl, &xu, &gl, &gu);
  for (int k = nlp.control_index(); k < nlp.num_variables(); ++k)
    summary->bounded = summary->bounded || std::isfinite(xl[k]) || std::isfinite(xu[k]);

  IpoptSettings settings;
  settings.tolerance = options.collocation.tolerance;
  settings.constraint_tolerance = options.collocation.tolerance;
  settings.max_iterations = options.max_iterations;
  if (std::isfinite(options.time_limit_seconds))
    settings.deadline = start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                    std::chrono::duration<double>(options.time_limit_seconds));
  double previous = std::numeric_limits<double>::quiet_NaN();
  const IpoptOutcome out = SolveWithIpopt(&nlp, settings, [&](const IpoptIteration& it) {
    IterationRecord record;
    record.iteration = it.iteration;
    record.cost = it.objective;
    record.cost_change = std::isfinite(previous) ? previous - it.objective : 0.0;
    record.gradient_norm = it.dual_infeasibility;
    record.relative_gradient_norm = it.dual_infeasibility / std::max(1.0, std::abs(it.objective));
    record.step_size = it.step;
    record.cumulative_time_seconds = it.seconds;
    previous = it.objective;
    summary->iterations.push_back(record);
    if (options.log_to_stdout) PrintIteration(it);
    if (options.iteration_callback) options.iteration_callback(record);
  });

  summary->termination_type = Termination(out);
  summary->num_iterations = out.iterations;
  summary->message = out.status + " after " + std::to_string(out.iterations) + " iterations";
  if (out.x.size() == nlp.num_variables()) {
    *c = nlp.Coefficients(out.x);
    report->nlp_cost = nlp.Objective(out.x);
    CostateEstimate(nlp, out.y, report);
  }
  report->status = out.status;
  report->passes.push_back({report->mesh_intervals, out.iterations, report->nlp_cost, out.seconds});
  if (!summary->iterations.empty()) {
    summary->initial_cost = summary->iterations.front().cost;
    summary->initial_gradient_norm = summary->iterations.front().gradient_norm;
    summary->final_gradient_norm = summary->iterations.back().gradient_norm;
    summary->final_relative_gradient_norm = summary->iterations.back().relative_gradient_norm;
  }
  summary->final_cost = report->nlp_cost;
  summary->total_time_seconds =
      std::chrono::duration<double>(common::Now() - start).count();
}

}  // namespace collocation
}  // namespace ocp
