#include "ocp/minimizers/minimizer_monitor.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "common/deadline.h"
#include "common/format_number.h"
#include "common/input_error.h"

namespace ocp {

const MinimizerOptions& MinimizerMonitor::Checked(const MinimizerOptions& options,
                                               Objective* objective, Eigen::VectorXd* c,
                                               SolverSummary* summary) {
  std::string error;
  if (!options.IsValid(&error)) throw common::InputError("MinimizerOptions", error);
  if (!objective) throw common::InputError("ocp::Minimize", "objective is null");
  if (!c || !summary) throw common::InputError("ocp::Minimize", "c and summary must be non-null");
  if (c->size() != objective->num_parameters())
    throw common::InputError("ocp::Minimize", "c has " + std::to_string(c->size()) +
                                               " entries, the objective " +
                                               std::to_string(objective->num_parameters()));
  if (!c->allFinite()) throw common::InputError("ocp::Minimize", "initial c is not finite");
  return options;
}

MinimizerMonitor::MinimizerMonitor(const MinimizerOptions& options, Objective* objective,
                                   Eigen::VectorXd* c, SolverSummary* summary)
    : options_(Checked(options, objective, c, summary)),
      objective_(objective),
      summary_(summary),
      box_(objective->lower_bounds(), objective->upper_bounds()),
      counters_at_start_(objective->counters()),
      start_(common::Now()) {
  *summary_ = SolverSummary();
  summary_->method = options.method;
  summary_->num_parameters = objective->num_parameters();
  summary_->bounded = box_.bounded();
  if (box_.size() != c->size())
    throw common::InputError("bounds", "bounds have " + std::to_string(box_.size()) +
                                        " entries, c " + std::to_string(c->size()));
  *c = box_.Project(*c);
  if (std::isfinite(options_.time_limit_seconds)) {
    has_deadline_ = true;
    objective_->SetDeadline(
        start_ + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                     std::chrono::duration<double>(options_.time_limit_seconds)));
  }
}

MinimizerMonitor::~MinimizerMonitor() {
  if (has_deadline_) objective_->SetDeadline(std::chrono::steady_clock::time_point::max());
}

double MinimizerMonitor::Seconds() const {
  return std::chrono::duration<double>(common::Now() - start_).count();
}

bool MinimizerMonitor::Evaluate(const Eigen::VectorXd& c, double* cost, Eigen::VectorXd* gradient,
                                std::string* error) {
  if (Cancelled()) {
    interrupted_ = true;
    if (error) *error = "interrupted";
    return false;
  }
  const auto t0 = common::Now();
  ++summary_->num_evaluations;
  if (gradient) ++summary_->num_gradient_evaluations;
  std::string message;
  bool ok = objective_->Evaluate(c, cost, gradient, &message);
  if (ok && !std::isfinite(*cost)) {
    ok = false;
    message = "non-finite cost " + std::to_string(*cost);
  }
  if (ok && gradient && !gradient->allFinite()) {
    ok = false;
    message = "non-finite gradient";
  }
  if (!ok) {
    ++summary_->num_failed_evaluations;
    if (message.empty()) message = "Objective::Evaluate failed (no message)";
    if (has_deadline_ && deadline_message_.empty() &&
        Seconds() > options_.time_limit_seconds)
      deadline_message_ = message;
    if (error) *error = message;
  }
  summary_->evaluation_time_seconds +=
      std::chrono::duration<double>(common::Now() - t0).count();
  return ok;
}

bool MinimizerMonitor::ObjectiveHessianVectorProduct(const Eigen::VectorXd& c,
                                                     const Eigen::VectorXd& d,
                                                     Eigen::VectorXd* Hd) {
  const auto t0 = common::Now();
  const bool ok = objective_->HessianVectorProduct(c, d, Hd) && Hd->allFinite();
  summary_->evaluation_time_seconds +=
      std::chrono::duration<double>(common::Now() - t0).count();
  if (ok) ++summary_->num_hessian_vector_products;
  return ok;
}

double MinimizerMonitor::StationarityNorm(const Eigen::VectorXd& c,
                                          const Eigen::VectorXd& g) const {
  const Eigen::VectorXd g_free = g.cwiseProduct(box_.FreeMask(c, g));
  return std::sqrt(std::max(0.0, g_free.dot(objective_->ApplyInverseGram(g_free))));
}

double MinimizerMonitor::Relative(double norm, double cost) {
  return norm / std::max(1.0, std::abs(cost));
}

void MinimizerMonitor::Record(IterationRecord record) {
  const double now = Seconds();
  const EvaluationCounters& counters = objective_->counters();
  record.iteration = static_cast<int>(summary_->iterations.size());
  record.relative_gradient_norm = Relative(record.gradient_norm, record.cost);
  record.evaluations = static_cast<int>(summary_->num_evaluations - evaluations_at_last_record_);
  record.forward_solves = counters.forward_solves - counters_at_start_.forward_solves;
  record.backward_solves = counters.backward_solves - counters_at_start_.backward_solves;
  record.iteration_time_seconds = now - last_record_seconds_;
  record.cumulative_time_seconds = now;
  last_record_seconds_ = now;
  evaluations_at_last_record_ = summary_->num_evaluations;

  if (summary_->iterations.empty()) {
    summary_->initial_cost = record.cost;
    summary_->initial_gradient_norm = record.gradient_norm;
  } else {
    summary_->num_iterations = record.iteration;
  }
  summary_->final_cost = record.cost;
  summary_->final_gradient_norm = record.gradient_norm;
  summary_->final_relative_gradient_norm = record.relative_gradient_norm;
  summary_->iterations.push_back(record);
  if (record.iteration == 0) reference_gradient_norm_ = record.gradient_norm;

  if (options_.log_to_stdout) PrintIterationLine(record);
  if (options_.iteration_callback) options_.iteration_callback(record);
}


bool MinimizerMonitor::StopBeforeIteration(double cost, double gradient_norm) {
  const double relative = Relative(gradient_norm, cost);
  if (relative <= options_.gradient_tolerance) {
    Finish(TerminationType::kConverged, "relative stationarity norm " + common::FormatScientific(relative) +
                                            " <= gradient_tolerance " +
                                            common::FormatScientific(options_.gradient_tolerance));
    return true;
  }
  if (summary_->num_iterations >= options_.max_iterations) {
    Finish(TerminationType::kNoConvergence,
           "max_iterations " + std::to_string(options_.max_iterations) +
               " reached; relative stationarity norm " + common::FormatScientific(relative));
    return true;
  }
  if (!EvaluationsLeft()) {
    Finish(TerminationType::kNoConvergence,
           "max_evaluations " + std::to_string(options_.max_evaluations) +
               " reached; relative stationarity norm " + common::FormatScientific(relative));
    return true;
  }
  if (Cancelled()) {
    Finish(TerminationType::kInterrupted,
           "interrupted; relative stationarity norm " + common::FormatScientific(relative) +
               " at the last accepted point, which is returned");
    return true;
  }
  const double seconds = Seconds();
  if (seconds > options_.time_limit_seconds) {
    Finish(TerminationType::kTimeLimit,
           "time limit " + common::FormatScientific(options_.time_limit_seconds) + " s exceeded after " +
               common::FormatScientific(seconds) + " s" +
               (deadline_message_.empty() ? "" : " (" + deadline_message_ + ")"));
    return true;
  }
  return false;
}

bool MinimizerMonitor::StopAfterStep(const IterationRecord& record) {
  const double relative = Relative(record.gradient_norm, record.cost);
  if (relative <= options_.gradient_tolerance) {
    Finish(TerminationType::kConverged, "relative stationarity norm " + common::FormatScientific(relative) +
                                            " <= gradient_tolerance " +
                                            common::FormatScientific(options_.gradient_tolerance));
    return true;
  }
  const double relative_change =
      std::abs(record.cost_change) / std::max(1.0, std::abs(record.cost));
  if (relative_change <= options_.cost_tolerance && record.step_norm > 0.0) {
    Finish(TerminationType::kConverged, "relative cost change " + common::FormatScientific(relative_change) +
                                            " <= cost_tolerance " +
                                            common::FormatScientific(options_.cost_tolerance) +
                                            " (relative stationarity norm " + common::FormatScientific(relative) + ")");
    return true;
  }
  if (record.step_norm == 0.0) {
    Finish(TerminationType::kNoProgress,
           "the accepted step did not change c; relative stationarity norm " + common::FormatScientific(relative) +
               " (J and its gradient are no more accurate than this)");
    return true;
  }
  // At the noise floor of J the iterates wander: J rises and falls by its noise and the
  // gradient norm has no trend. An exact J rises only through rounding, and while the method
  // converges the gradient norm keeps halving, which resets the count.
  if (record.gradient_norm < 0.5 * reference_gradient_norm_) {
    reference_gradient_norm_ = record.gradient_norm;
    rises_ = 0;
  } else if (record.cost_change < 0.0) {
    ++rises_;
  }
  if (rises_ >= kMaxRises) {
    Finish(TerminationType::kNoProgress,
           std::to_string(kMaxRises) + " steps raised J within its noise (" +
               common::FormatScientific(options_.line_search_cost_noise) +
               " relative) since the stationarity norm last halved; relative stationarity norm " +
               common::FormatScientific(relative) + ": J and its gradient are no more accurate than this");
    return true;
  }
  return false;
}

void MinimizerMonitor::Finish(TerminationType type, const std::string& message) {
  const bool failure =
      type == TerminationType::kEvaluationFailure || type == TerminationType::kLineSearchFailure;
  const bool evaluated = !summary_->iterations.empty();
  if (failure && interrupted_) {
    type = TerminationType::kInterrupted;
    summary_->message = evaluated ? "interrupted; the last accepted point is returned"
                                  : "interrupted before the initial point was evaluated";
  } else if (failure && !deadline_message_.empty()) {
    type = TerminationType::kTimeLimit;
    summary_->message = "time limit " + common::FormatScientific(options_.time_limit_seconds) + " s: " +
                        deadline_message_ +
                        (evaluated ? "; the last accepted point is returned"
                                   : "; no point was evaluated: the initial point is returned "
                                     "unevaluated");
  } else {
    summary_->message = message;
  }
  summary_->termination_type = type;
  // No point evaluated: no cost or gradient norm to report, and none is made up.
  if (!evaluated) {
    summary_->initial_cost = summary_->final_cost = std::nan("");
    summary_->initial_gradient_norm = summary_->final_gradient_norm = std::nan("");
    summary_->final_relative_gradient_norm = std::nan("");
  }
  if (has_deadline_) {
    objective_->SetDeadline(std::chrono::steady_clock::time_point::max());
    has_deadline_ = false;
  }
  const EvaluationCounters& counters = objective_->counters();
  summary_->forward_solves = counters.forward_solves - counters_at_start_.forward_solves;
  summary_->backward_solves = counters.backward_solves - counters_at_start_.backward_solves;
  summary_->total_time_seconds = Seconds();
}

bool MinimizerMonitor::EvaluateInitialPoint(const Eigen::VectorXd& c, double* cost,
                                            Eigen::VectorXd* gradient, double* gradient_norm) {
  std::string error;
  if (!Evaluate(c, cost, gradient, &error)) {
    Finish(TerminationType::kEvaluationFailure, "initial point: " + error);
    return false;
  }
  *gradient_norm = StationarityNorm(c, *gradient);
  IterationRecord initial;
  initial.cost = *cost;
  initial.gradient_norm = *gradient_norm;
  Record(initial);
  return true;
}

}  // namespace ocp
