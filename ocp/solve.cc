#include "ocp/solve.h"

#include <algorithm>
#include <chrono>
#include <cstdio>

#include "dae/input_error.h"
#include "ocp/lbfgsb.h"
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

bool UsesAccuracyContinuation(const SolverOptions& options) {
  return options.accuracy_continuation &&
         (options.method == Method::kLbfgs || options.method == Method::kNewtonCg) &&
         options.continuation_rtol > options.integrator.rtol &&
         options.gradient_tolerance < options.continuation_gradient_tolerance &&
         options.max_iterations > 0 && options.max_evaluations > 1;
}

SolverOptions ContinuationStageOptions(const SolverOptions& options) {
  SolverOptions loose = options;
  const double factor = options.continuation_rtol / options.integrator.rtol;
  loose.integrator.rtol = options.continuation_rtol;
  loose.integrator.atol = options.integrator.atol * factor;
  loose.gradient_tolerance = options.continuation_gradient_tolerance;
  loose.line_search_cost_noise = std::min(0.1, options.line_search_cost_noise * factor);
  return loose;
}

namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// The records of the stages as one log: iterations, cumulative solve counts and times continue
// across the switch, and the second stage's iteration 0 (the tight evaluation of the point
// reached) is no step: its evaluation joins the next record.
class StageLog {
 public:
  StageLog(const SolverOptions& options, SolverSummary* total)
      : options_(options), total_(total) {}

  // Starts stage `stage` (0, 1) at `seconds` into the solve.
  void BeginStage(int stage, double seconds) {
    stage_ = stage;
    if (stage > 0) {
      iteration_offset_ = static_cast<int>(total_->iterations.size()) - 1;
      forward_offset_ = total_->forward_solves;
      backward_offset_ = total_->backward_solves;
    }
    time_offset_ = seconds;
  }

  void Add(IterationRecord record) {
    if (stage_ > 0 && record.iteration == 0) {
      pending_evaluations_ += record.evaluations;
      return;
    }
    record.iteration += iteration_offset_;
    record.forward_solves += forward_offset_;
    record.backward_solves += backward_offset_;
    record.cumulative_time_seconds += time_offset_;
    record.evaluations += pending_evaluations_;
    pending_evaluations_ = 0;
    total_->iterations.push_back(record);
    if (options_.log_to_stdout) {
      if (record.iteration == 0) std::printf("%s\n", FormatIterationHeader().c_str());
      std::printf("%s\n", FormatIterationLine(record).c_str());
      std::fflush(stdout);
    }
    if (options_.iteration_callback) options_.iteration_callback(record);
  }

 private:
  const SolverOptions& options_;
  SolverSummary* total_;
  int stage_ = 0;
  int iteration_offset_ = 0;
  long forward_offset_ = 0, backward_offset_ = 0;
  double time_offset_ = 0.0;
  int pending_evaluations_ = 0;
};

// Adds a stage's counters to *total (the iteration records come through StageLog).
void AddCounters(const SolverSummary& stage, SolverSummary* total) {
  total->num_iterations += stage.num_iterations;
  total->num_evaluations += stage.num_evaluations;
  total->num_gradient_evaluations += stage.num_gradient_evaluations;
  total->num_failed_evaluations += stage.num_failed_evaluations;
  total->num_hessian_vector_products += stage.num_hessian_vector_products;
  total->num_cg_iterations += stage.num_cg_iterations;
  total->forward_solves += stage.forward_solves;
  total->backward_solves += stage.backward_solves;
  total->evaluation_time_seconds += stage.evaluation_time_seconds;
}

void RunMinimizer(const SolverOptions& options, Objective* objective, Eigen::VectorXd* c,
                  SolverSummary* summary, LbfgsPairs* pairs) {
  if (options.method == Method::kLbfgs) {
    MinimizeLbfgsb(options, objective, c, summary, pairs);
  } else {
    Minimize(options, objective, c, summary);
  }
}

// Minimises on a loose objective, then on *objective from where that stopped.
// *loose_solution receives the loose objective's integrator statistics and times.
void MinimizeWithContinuation(const SolverOptions& options, const Problem& problem,
                              OcpObjective* objective, Eigen::VectorXd* c,
                              SolverSummary* summary, Solution* loose_solution) {
  const Clock::time_point start = Clock::now();
  *summary = SolverSummary();
  StageLog log(options, summary);
  auto stage_options = [&](SolverOptions stage) {
    stage.log_to_stdout = false;
    stage.iteration_callback = [&log](const IterationRecord& r) { log.Add(r); };
    return stage;
  };

  // Stage 1: loose tolerances.
  const SolverOptions loose = stage_options(ContinuationStageOptions(options));
  SolverSummary first;
  LbfgsPairs pairs;
  {
    OcpObjective loose_objective(problem, loose.integrator);
    Eigen::VectorXd x = *c;
    log.BeginStage(0, 0.0);
    RunMinimizer(loose, &loose_objective, &x, &first, &pairs);
    if (first.IsSolutionUsable()) *c = x;
    loose_solution->forward_stats = loose_objective.forward_stats();
    loose_solution->backward_stats = loose_objective.backward_stats();
    loose_solution->forward_seconds = loose_objective.forward_seconds();
    loose_solution->backward_seconds = loose_objective.backward_seconds();
  }
  AddCounters(first, summary);
  summary->method = first.method;
  summary->num_parameters = first.num_parameters;
  summary->bounded = first.bounded;
  summary->initial_cost = first.initial_cost;
  summary->initial_gradient_norm = first.initial_gradient_norm;
  auto finish_with = [&](const SolverSummary& last) {
    summary->termination_type = last.termination_type;
    summary->message = last.message;
    summary->final_cost = last.final_cost;
    summary->final_gradient_norm = last.final_gradient_norm;
    summary->final_relative_gradient_norm = last.final_relative_gradient_norm;
    summary->total_time_seconds = SecondsSince(start);
  };

  // Stage 2: the requested tolerances, with what is left of the budgets.
  SolverOptions tight = stage_options(options);
  tight.max_iterations = std::max(0, options.max_iterations - first.num_iterations);
  tight.max_evaluations = options.max_evaluations - static_cast<int>(first.num_evaluations);
  tight.time_limit_seconds = options.time_limit_seconds - SecondsSince(start);
  if (first.termination_type == TerminationType::kTimeLimit || tight.max_evaluations < 1 ||
      !(tight.time_limit_seconds > 0.0)) {
    finish_with(first);
    return;
  }
  if (options.log_to_stdout) {
    std::printf("accuracy continuation: rtol %.1e -> %.1e after %d iterations (%s)\n",
                loose.integrator.rtol, options.integrator.rtol, first.num_iterations,
                first.message.c_str());
    std::fflush(stdout);
  }
  SolverSummary second;
  log.BeginStage(1, SecondsSince(start));
  RunMinimizer(tight, objective, c, &second, &pairs);
  AddCounters(second, summary);
  finish_with(second);
}

}  // namespace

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
  Solution loose;  // the first stage's integration work, if any
  if (UsesAccuracyContinuation(options)) {
    MinimizeWithContinuation(options, problem, &objective, &c, summary, &loose);
  } else {
    Minimize(options, &objective, &c, summary);
  }

  *solution = Solution();
  solution->problem = problem.name;
  solution->coefficients = c;
  solution->ok = objective.Simulate(c, output_times, &solution->trajectory, &solution->cost,
                                    &solution->gradient, &solution->adjoint, &solution->message);
  solution->terminal_cost = objective.terminal_cost();
  solution->running_cost = objective.running_cost();
  solution->forward_stats = objective.forward_stats();
  solution->forward_stats.Add(loose.forward_stats);
  solution->backward_stats = objective.backward_stats();
  solution->backward_stats.Add(loose.backward_stats);
  solution->forward_seconds = objective.forward_seconds() + loose.forward_seconds;
  solution->backward_seconds = objective.backward_seconds() + loose.backward_seconds;
}

}  // namespace ocp
