#include "ocp/solve.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>

#include "common/deadline.h"
#include "common/input_error.h"
#include "ocp/constrained_solve.h"
#include "ocp/collocation/collocation_constraints.h"
#include "ocp/collocation/collocation_solve.h"
#include "ocp/minimizers/lbfgs.h"
#include "ocp/minimizers/minimize.h"
#include "ocp/objective/ocp_objective.h"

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

namespace {
bool StagedMethod(const SolverOptions& options) {
  // Every method: the sweep gains from the stages as much as the others (it keeps no memory
  // between stages; it restarts its Anderson history).
  return options.max_iterations > 0 && options.max_evaluations > 1;
}
}  // namespace

bool UsesAccuracyContinuation(const SolverOptions& options) {
  return options.accuracy_continuation && StagedMethod(options) &&
         options.continuation_rtol > options.integrator.rtol &&
         options.gradient_tolerance < options.continuation_gradient_tolerance;
}

bool UsesMeshContinuation(const SolverOptions& options, const Problem& problem,
                          bool warm_start) {
  return options.mesh_continuation_intervals > 0 && StagedMethod(options) && !warm_start &&
         2 * options.mesh_continuation_intervals <= problem.control.intervals &&
         options.gradient_tolerance < options.mesh_continuation_gradient_tolerance;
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

Problem CoarseProblem(const Problem& problem, int intervals) {
  Problem coarse = problem;
  coarse.control.intervals = intervals;
  if (problem.control.initial_coefficients.size()) {
    coarse.control.initial_coefficients =
        ProlongCoefficients(problem, problem.control.initial_coefficients, coarse);
  }
  return coarse;
}

// Exact when to's grid refines from's (PWC, PWL, and the cubic spline, whose Interpolate
// reproduces every spline of its space: spline_test.cc), otherwise an interpolant.
Eigen::VectorXd ProlongCoefficients(const Problem& from, const Eigen::VectorXd& c,
                                    const Problem& to) {
  const ControlParameterization source = from.MakeParameterization();
  return to.MakeParameterization().Interpolate(
      [&](double t) { return Eigen::VectorXd(source.Sample(c, {t}).col(0)); });
}

LbfgsPairs ProlongPairs(const Problem& from, const LbfgsPairs& pairs, const Problem& to) {
  const ControlParameterization source = from.MakeParameterization();
  const ControlParameterization target = to.MakeParameterization();
  LbfgsPairs out;
  for (size_t i = 0; i < pairs.s.size(); ++i) {
    out.s.push_back(ProlongCoefficients(from, pairs.s[i], to));
    out.y.push_back(
        target.ApplyGram(ProlongCoefficients(from, source.ApplyInverseGram(pairs.y[i]), to)));
  }
  return out;
}

namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(common::Now() - start).count();
}

// The records of the stages as one log: iterations, cumulative solve counts and times continue
// across the switches, and a later stage's iteration 0 (the evaluation of the point reached,
// on the new objective) is no step: its evaluation joins the next record.
class StageLog {
 public:
  StageLog(const SolverOptions& options, SolverSummary* total)
      : options_(options), total_(total) {}

  // Starts a stage at `seconds` into the solve.
  void BeginStage(double seconds) {
    first_stage_ = total_->iterations.empty();
    iteration_offset_ = first_stage_ ? 0 : static_cast<int>(total_->iterations.size()) - 1;
    forward_offset_ = total_->forward_solves;
    backward_offset_ = total_->backward_solves;
    time_offset_ = seconds;
  }

  void Add(IterationRecord record) {
    if (!first_stage_ && record.iteration == 0) {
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
    if (options_.log_to_stdout) PrintIterationLine(record);
    if (options_.iteration_callback) options_.iteration_callback(record);
  }

 private:
  const SolverOptions& options_;
  SolverSummary* total_;
  bool first_stage_ = true;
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
    MinimizeLbfgs(options, objective, c, summary, pairs);
  } else {
    Minimize(options, objective, c, summary);
  }
}

// One stage of a continuation: the problem (the requested one or its coarse version) and the
// options it is minimised with.
struct Stage {
  const Problem* problem;
  SolverOptions options;
  const char* what;
};

// Adds the integration work of an objective to *work (statistics and times only).
void AddWork(const OcpObjective& objective, Solution* work) {
  work->forward_stats.Add(objective.forward_stats());
  work->backward_stats.Add(objective.backward_stats());
  work->forward_seconds += objective.forward_seconds();
  work->backward_seconds += objective.backward_seconds();
}

// A stage's options: its own, with what is left of the solve's budgets, its records going to
// the solve's log.
SolverOptions StageOptions(const SolverOptions& options, const Stage& stage,
                           const SolverSummary& summary, double seconds, bool first_stage,
                           StageLog* log) {
  SolverOptions stage_options = stage.options;
  stage_options.log_to_stdout = false;
  stage_options.iteration_callback = [log](const IterationRecord& r) { log->Add(r); };
  stage_options.max_iterations = std::max(0, options.max_iterations - summary.num_iterations);
  stage_options.max_evaluations =
      options.max_evaluations - static_cast<int>(summary.num_evaluations);
  stage_options.time_limit_seconds = options.time_limit_seconds - seconds;
  // The first stage always runs, with at least the smallest positive limit: a limit used up
  // before it started cuts off its first evaluation and ends as kTimeLimit, not as invalid
  // options (a non-positive time_limit_seconds).
  if (first_stage) {
    stage_options.time_limit_seconds =
        std::max(stage_options.time_limit_seconds, std::numeric_limits<double>::min());
  }
  return stage_options;
}

// The message of a solve in stages that stopped in its last stage `last`: a stage runs with what
// is left of the time limit and of the iteration and evaluation budgets, so its own message
// quotes those remainders; lead with the solve's.
std::string StagedMessage(const SolverOptions& options, const SolverSummary& last,
                          size_t num_stages, const char* current_what, double seconds,
                          const SolverSummary& summary) {
  if (last.termination_type == TerminationType::kTimeLimit && num_stages > 1) {
    char text[160];
    std::snprintf(text, sizeof text, "time limit %.3e s exceeded after %.3e s, in the %s stage: ",
                  options.time_limit_seconds, seconds, current_what);
    return text + last.message;
  }
  if (last.termination_type == TerminationType::kNoConvergence && num_stages > 1) {
    return "max_iterations " + std::to_string(options.max_iterations) +
           " / max_evaluations " + std::to_string(options.max_evaluations) +
           " of the solve used up (" + std::to_string(summary.num_iterations) +
           " iterations, " + std::to_string(summary.num_evaluations) + " evaluations), in the " +
           current_what + " stage: " + last.message;
  }
  return last.message;
}

// Minimises stage by stage; the last stage is the requested problem and options, on
// *objective. *c is on the last stage's grid on return (and expected on the first's on entry).
// *work receives the integration work of the other stages' objectives.
void MinimizeInStages(const SolverOptions& options, const std::vector<Stage>& stages,
                      OcpObjective* objective, Eigen::VectorXd* c, SolverSummary* summary,
                      Solution* work) {
  const Clock::time_point start = common::Now();
  *summary = SolverSummary();
  StageLog log(options, summary);
  LbfgsPairs pairs;
  SolverSummary last;
  const Problem* current = stages.front().problem;  // the grid *c is on
  const char* current_what = stages.front().what;
  double first_scale = 0.0;  // of the first stage's objective, for the later ones
  for (size_t i = 0; i < stages.size(); ++i) {
    const Stage& stage = stages[i];
    const bool final_stage = i + 1 == stages.size();

    SolverOptions stage_options =
        StageOptions(options, stage, *summary, SecondsSince(start), i == 0, &log);
    if (i > 0) {
      if (last.termination_type == TerminationType::kTimeLimit ||
          last.termination_type == TerminationType::kInterrupted ||
          stage_options.max_evaluations < 1 || !(stage_options.time_limit_seconds > 0.0))
        break;
      // The previous stage's start already met its tolerance (PD-2a: u = 0 is optimal): a
      // loose stage would only evaluate it once more.
      if (!final_stage && last.termination_type == TerminationType::kConverged &&
          last.num_iterations == 0)
        continue;
      if (options.log_to_stdout) {
        std::printf("continuation: %s (rtol %.1e, %d intervals) after %d iterations (%s)\n",
                    stage.what, stage.options.integrator.rtol, stage.problem->control.intervals,
                    summary->num_iterations, last.message.c_str());
        std::fflush(stdout);
      }
    }
    if (stage.problem != current) {
      *c = ProlongCoefficients(*current, *c, *stage.problem);
      pairs = ProlongPairs(*current, pairs, *stage.problem);
      current = stage.problem;
    }
    std::unique_ptr<OcpObjective> own;
    OcpObjective* stage_objective = objective;
    if (!final_stage) {
      own = std::make_unique<OcpObjective>(*stage.problem, stage.options.integrator);
      own->set_thread_budget(options.thread_budget);
      stage_objective = own.get();
    }
    if (i > 0 && stage_objective->first_running_cost_scale() == 0.0)
      stage_objective->set_first_running_cost_scale(first_scale);
    Eigen::VectorXd x = *c;
    log.BeginStage(SecondsSince(start));
    current_what = stage.what;
    SolverSummary result;
    RunMinimizer(stage_options, stage_objective, &x, &result, &pairs);
    if (result.IsSolutionUsable() || final_stage) *c = x;
    if (i == 0) first_scale = stage_objective->first_running_cost_scale();
    if (own) AddWork(*own, work);
    AddCounters(result, summary);
    if (i == 0) {
      summary->method = result.method;
      summary->initial_cost = result.initial_cost;
      summary->initial_gradient_norm = result.initial_gradient_norm;
    }
    summary->num_parameters = result.num_parameters;
    summary->bounded = result.bounded;
    last = result;
  }
  // Stopped before the last stage (time limit, budget): *c back on the requested grid.
  if (current != stages.back().problem)
    *c = ProlongCoefficients(*current, *c, *stages.back().problem);
  summary->termination_type = last.termination_type;
  summary->message = StagedMessage(options, last, stages.size(), current_what,
                                   SecondsSince(start), *summary);
  summary->final_cost = last.final_cost;
  summary->final_gradient_norm = last.final_gradient_norm;
  summary->final_relative_gradient_norm = last.final_relative_gradient_norm;
  summary->total_time_seconds = SecondsSince(start);
}

// The shooting path: the continuation stages (coarse grid, loose tolerances) and the requested
// problem, minimised on *objective; *work gets the other stages' integration work.
void MinimizeByShooting(const SolverOptions& options, const Problem& problem, bool warm_start,
                        OcpObjective* objective, Eigen::VectorXd* c, SolverSummary* summary,
                        Solution* work) {
  // The stages: coarse grid (loose), requested grid loose, requested grid as asked.
  const bool loose_first = UsesAccuracyContinuation(options);
  const bool coarse_first = UsesMeshContinuation(options, problem, warm_start);
  const SolverOptions loose = ContinuationStageOptions(options);
  Problem coarse;
  std::vector<Stage> stages;
  if (coarse_first) {
    coarse = CoarseProblem(problem, options.mesh_continuation_intervals);
    SolverOptions coarse_options = loose_first ? loose : options;
    coarse_options.gradient_tolerance = options.mesh_continuation_gradient_tolerance;
    stages.push_back({&coarse, coarse_options, "coarse grid"});
    *c = coarse.InitialCoefficients();
  }
  if (loose_first) stages.push_back({&problem, loose, "requested grid, loose tolerances"});
  stages.push_back({&problem, options, "requested grid and tolerances"});

  if (stages.size() > 1) {
    MinimizeInStages(options, stages, objective, c, summary, work);
  } else {
    Minimize(options, objective, c, summary);
  }
}

}  // namespace

void Solve(const SolverOptions& options, const Problem& problem,
           const std::vector<double>& output_times, const Eigen::VectorXd& initial_coefficients,
           SolverSummary* summary, Solution* solution) {
  std::string error;
  if (!options.IsValid(&error)) throw common::InputError("solver options", error);
  // The lifted transcription imposes the terminal constraints itself (NLP rows; the method
  // keys are the shooting path's).
  const bool collocation = options.transcription == Transcription::kCollocation;
  if (!collocation && IsConstrainedMethod(options.method)) {
    SolveConstrained(options, problem, output_times, initial_coefficients, summary, solution);
    return;
  }
  if (!collocation && problem.has_constraints())
    throw common::InputError("solver options",
                             std::string("method ") + MethodName(options.method) +
                                 " cannot impose constraints: use ipopt or gradient_projection");
  OcpObjective objective(problem, options.integrator);
  objective.set_thread_budget(options.thread_budget);
  Eigen::VectorXd c =
      initial_coefficients.size() ? initial_coefficients : problem.InitialCoefficients();
  // The problem's own initial guess passed explicitly (as the CLI does) is no warm start.
  const bool warm_start = initial_coefficients.size() > 0 &&
                          (initial_coefficients.size() != c.size() ||
                           initial_coefficients != problem.InitialCoefficients());
  if (c.size() != objective.num_parameters())
    throw common::InputError("initial coefficients",
                          "expected " + std::to_string(objective.num_parameters()) +
                              " values, got " + std::to_string(c.size()));

  Solution work;  // the shooting path's other stages' integration work
  if (options.transcription == Transcription::kCollocation) {
    // The lifted transcription has no continuation stages: IPOPT's Newton steps need none.
    collocation::CollocationReport report;
    collocation::MinimizeByCollocation(options, problem, &c, summary, &report);
    summary->collocation = report;
  } else {
    MinimizeByShooting(options, problem, warm_start, &objective, &c, summary, &work);
  }

  *solution = Solution();
  solution->problem = problem.name;
  solution->coefficients = c;
  // A cancelled solve ends now: the final forward and backward solve is work nobody waits for.
  if (summary->termination_type == TerminationType::kInterrupted) {
    solution->message = "interrupted";
    return;
  }
  solution->ok = objective.Simulate(c, output_times, &solution->trajectory, &solution->cost,
                                    &solution->gradient, &solution->adjoint, &solution->message);
  if (summary->collocation.used && solution->ok) {
    collocation::CompareCostate(solution->adjoint, problem.model->nq(), &summary->collocation);
    if (problem.has_constraints())
      collocation::ApplyConstraintVerdict(
          options,
          collocation::ConstraintReports(options, problem, summary->collocation, c,
                                         solution->trajectory),
          summary);
  }
  solution->terminal_cost = objective.terminal_cost();
  solution->running_cost = objective.running_cost();
  solution->forward_stats = objective.forward_stats();
  solution->forward_stats.Add(work.forward_stats);
  solution->backward_stats = objective.backward_stats();
  solution->backward_stats.Add(work.backward_stats);
  solution->forward_seconds = objective.forward_seconds() + work.forward_seconds;
  solution->backward_seconds = objective.backward_seconds() + work.backward_seconds;
}

}  // namespace ocp
