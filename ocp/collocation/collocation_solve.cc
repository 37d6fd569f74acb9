#include "ocp/collocation/collocation_solve.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <numeric>

#include "common/deadline.h"
#include "common/input_error.h"
#include "dae/forward_integrator.h"
#include "ocp/collocation/collocation_nlp.h"
#include "optim/sparse_ipopt_solver.h"
#include "ocp/collocation/mesh_refinement.h"
#include "ocp/collocation/radau_iia.h"
#include "ocp/objective/ocp_objective.h"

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

TerminationType Termination(const optim::IpoptOutcome& out) {
  if (out.converged) return TerminationType::kConverged;
  if (out.time_limit) return TerminationType::kTimeLimit;
  if (out.iteration_limit) return TerminationType::kNoConvergence;
  if (out.status.find("infeasible") != std::string::npos) return TerminationType::kInfeasible;
  return out.x.size() ? TerminationType::kNoProgress : TerminationType::kEvaluationFailure;
}

void PrintIteration(const optim::IpoptIteration& it) {
  if (it.iteration == 0)
    std::printf("%5s %18s %10s %10s %9s %9s %9s\n", "iter", "J (NLP)", "inf_pr", "inf_du",
                "mu", "alpha", "time");
  std::printf("%5d %18.10e %10.3e %10.3e %9.2e %9.2e %9.3f\n", it.iteration, it.objective,
              it.primal_infeasibility, it.dual_infeasibility, it.barrier, it.step, it.seconds);
  std::fflush(stdout);
}

}  // namespace

void CostateEstimate(const CollocationNlp& nlp, const Eigen::VectorXd& x, const Eigen::VectorXd& y,
                     CollocationReport* report) {
  const int nq = nlp.v_index(0) - nlp.q_index(0);
  const int k = nlp.mesh().size();
  report->node_times.resize(k);
  report->costate_q.resize(nq, k);
  report->costate_v.resize(nq, k);
  for (int i = 0; i < k; ++i) {
    const int point = 3 * i + 2;
    const double weight = nlp.Step(x, i) * Radau().b[2];
    const double t0 = nlp.mesh().interval(0).t, ratio = nlp.Step(x, i) / nlp.mesh().interval(i).h;
    report->node_times[i] = t0 + (nlp.mesh().StageTime(i, 2) - t0) * ratio;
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

namespace {

bool Cancelled(const SolverOptions& options) {
  return options.cancel != nullptr && options.cancel->load();
}

double Seconds(common::TimePoint since) {
  return std::chrono::duration<double>(common::Now() - since).count();
}

// IPOPT relaxes the constraint rows' bounds by bound_relax_factor max(1, |bound|): small enough
// that an active inequality ends within a tenth of constraint_tolerance of its bound.
double BoundRelaxation(const SolverOptions& options, const Problem& problem) {
  double largest = 1.0;
  auto add = [&](double lower, double upper) {
    for (double b : {lower, upper})
      if (std::isfinite(b)) largest = std::max(largest, std::abs(b));
  };
  for (const TerminalConstraint& c : problem.terminal_constraints) add(c.lower, c.upper);
  for (const PathConstraint& c : problem.path_constraints) add(c.lower, c.upper);
  for (const IntegralConstraint& c : problem.integral_constraints) add(c.lower, c.upper);
  return std::min(1e-8, 0.1 * options.constraint_tolerance / largest);
}

optim::IpoptSettings Settings(const SolverOptions& options, const Problem& problem,
                              common::TimePoint start) {
  optim::IpoptSettings settings;
  if (problem.has_constraints()) settings.bound_relax_factor = BoundRelaxation(options, problem);
  settings.tolerance = options.collocation.tolerance;
  settings.constraint_tolerance = options.collocation.tolerance;
  settings.max_iterations = options.max_iterations;
  if (std::isfinite(options.time_limit_seconds))
    settings.deadline = start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                    std::chrono::duration<double>(options.time_limit_seconds));
  return settings;
}

// One IPOPT solve on nlp's mesh; its iterations are appended to summary's (numbered on from
// the previous passes', times since `start`).
optim::IpoptOutcome SolvePass(const SolverOptions& options, const optim::IpoptSettings& settings,
                       common::TimePoint start, CollocationNlp* nlp,
                       SolverSummary* summary) {
  const int offset = summary->iterations.empty() ? 0 : summary->iterations.back().iteration + 1;
  const double t0 = Seconds(start);
  double previous = std::numeric_limits<double>::quiet_NaN();
  return optim::SolveWithIpopt(nlp, settings, [&](const optim::IpoptIteration& it) {
    IterationRecord record;
    record.iteration = offset + it.iteration;
    record.cost = it.objective;
    record.cost_change = std::isfinite(previous) ? previous - it.objective : 0.0;
    record.gradient_norm = it.dual_infeasibility;
    record.relative_gradient_norm = it.dual_infeasibility / std::max(1.0, std::abs(it.objective));
    record.step_size = it.step;
    record.cumulative_time_seconds = t0 + it.seconds;
    previous = it.objective;
    summary->iterations.push_back(record);
    if (options.log_to_stdout) {
      optim::IpoptIteration shown = it;
      shown.iteration = record.iteration;
      shown.seconds = record.cumulative_time_seconds;
      PrintIteration(shown);
    }
    if (options.iteration_callback) options.iteration_callback(record);
  });
}

// J of c simulated by IDAS (forward only); NaN when the simulation fails.
double ResimulatedCost(const SolverOptions& options, const Problem& problem,
                       const Eigen::VectorXd& c) {
  OcpObjective objective(problem, options.integrator);
  double cost = std::numeric_limits<double>::quiet_NaN();
  std::string error;
  if (!objective.Evaluate(c, &cost, nullptr, &error)) return std::numeric_limits<double>::quiet_NaN();
  return cost;
}

void FillSummary(const optim::IpoptOutcome& out, int iterations, common::TimePoint start,
                 SolverSummary* summary) {
  summary->termination_type = Termination(out);
  summary->num_iterations = iterations;
  summary->message = out.status + " after " + std::to_string(iterations) + " iterations";
  if (!summary->iterations.empty()) {
    summary->initial_cost = summary->iterations.front().cost;
    summary->initial_gradient_norm = summary->iterations.front().gradient_norm;
    summary->final_gradient_norm = summary->iterations.back().gradient_norm;
    summary->final_relative_gradient_norm = summary->iterations.back().relative_gradient_norm;
  }
  summary->total_time_seconds = Seconds(start);
}

}  // namespace

void MinimizeByCollocation(const SolverOptions& options, const Problem& problem, Eigen::VectorXd* c,
                           SolverSummary* summary, CollocationReport* report,
                           FreeFinalTime free_tf) {
  if (free_tf.free && options.collocation.refinement_tolerance > 0.0)
    throw common::InputError("solver.collocation_refinement_tolerance",
                             "the mesh refinement does not take a free final time yet (its "
                             "re-simulation is on the problem's fixed horizon): leave it 0");
  const auto start = common::Now();
  *summary = SolverSummary();
  *report = CollocationReport();
  report->used = true;
  report->refined = options.collocation.refinement_tolerance > 0.0;
  summary->num_parameters = static_cast<int>(c->size());
  const ControlParameterization p = problem.MakeParameterization();
  dae::ForwardIntegrator forward(*problem.model, options.integrator);
  const dae::ConsistentState x0 = forward.MakeConsistent(
      problem.t0, problem.InitialPositions(), problem.InitialVelocities(),
      ParameterizedControl(p, *c), problem.held_q, problem.held_v, problem.max_initial_correction);
  const optim::IpoptSettings settings = Settings(options, problem, start);
  const double tol = options.collocation.refinement_tolerance;
  CollocationMesh mesh = CollocationMesh::Uniform(p, options.collocation.subintervals);
  optim::IpoptOutcome out;
  int iterations = 0;
  for (int pass = 0;; ++pass) {
    CollocationNlp nlp(problem, mesh, x0, free_tf);
    nlp.set_starting_point(StartingPoint(problem, nlp, x0, *c, &forward, &report->start));
    Eigen::VectorXd xl, xu, gl, gu;
    nlp.Bounds(&xl, &xu, &gl, &gu);
    for (int k = nlp.control_index(); k < nlp.num_variables(); ++k)
      summary->bounded = summary->bounded || std::isfinite(xl[k]) || std::isfinite(xu[k]);
    report->mesh_intervals = nlp.mesh().size();
    report->subintervals = mesh.subintervals();
    report->variables = nlp.num_variables();
    report->constraints = nlp.num_constraints();
    report->jacobian_nonzeros = static_cast<long>(nlp.JacobianRows().size());
    report->hessian_nonzeros = static_cast<long>(nlp.HessianRows().size());
    const std::clock_t cpu = std::clock();
    out = SolvePass(options, settings, start, &nlp, summary);
    report->ipopt_cpu_seconds += static_cast<double>(std::clock() - cpu) / CLOCKS_PER_SEC;
    iterations += out.iterations;
    report->ipopt_seconds += out.seconds;
    MeshPass record;
    record.intervals = report->mesh_intervals;
    record.iterations = out.iterations;
    record.status = out.status;
    record.seconds = out.seconds;
    const bool solved = out.x.size() == nlp.num_variables();
    if (solved) {
      *c = nlp.Coefficients(out.x);
      report->nlp_cost = record.nlp_cost = nlp.Objective(out.x);
      report->tf = nlp.FinalTime(out.x);
      report->terminal_multipliers = Eigen::VectorXd(nlp.num_terminal_rows());
      for (int k = 0; k < nlp.num_terminal_rows(); ++k)
        report->terminal_multipliers[k] = out.y[nlp.terminal_row(k)];
      const int np = static_cast<int>(problem.path_constraints.size());
      report->path_multipliers = Eigen::VectorXd::Zero(np);
      for (int k = 0; k < np; ++k)
        for (int s = -1; s < nlp.num_points(); ++s)
          report->path_multipliers[k] += out.y[nlp.path_row(k, s)];
      const int ni = static_cast<int>(problem.integral_constraints.size());
      report->integral_multipliers = Eigen::VectorXd(ni);
      for (int k = 0; k < ni; ++k) report->integral_multipliers[k] = out.y[nlp.integral_row(k)];
      CostateEstimate(nlp, out.x, out.y, report);
    }
    report->status = out.status;
    const bool go_on = report->refined && solved && out.converged && !Cancelled(options);
    std::vector<double> eta;
    if (go_on) {
      eta = IntervalErrorEstimates(nlp, out.x, out.y);
      record.estimated_error = std::accumulate(eta.begin(), eta.end(), 0.0);
      record.resimulated_cost = ResimulatedCost(options, problem, *c);
      report->refinement_met = std::abs(record.nlp_cost - record.resimulated_cost) <=
                               tol * std::max(1.0, std::abs(record.resimulated_cost));
    }
    report->passes.push_back(record);
    if (!go_on || report->refinement_met || pass >= options.collocation.max_refinements) break;
    const std::vector<int> next = RefinedSubintervals(
        mesh, eta, tol * std::max(1.0, std::abs(record.resimulated_cost)),
        options.collocation.max_subintervals);
    if (next == mesh.subintervals()) break;
    mesh = CollocationMesh(p, next);
  }
  FillSummary(out, iterations, start, summary);
  summary->final_cost = report->nlp_cost;
  if (report->refined && !report->refinement_met && out.converged)
    summary->message += "; the mesh refinement did not reach collocation_refinement_tolerance";
  report->setup_seconds = summary->total_time_seconds - report->ipopt_seconds;
}

}  // namespace collocation
}  // namespace ocp
