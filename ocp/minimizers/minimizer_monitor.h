// Bookkeeping shared by the minimisers behind ocp::Minimize: counted and timed evaluations,
// the stationarity norm, the stopping tests of MinimizerOptions, the iteration log (summary,
// stdout, callback) and the final summary fields. The minimisers only do mathematics.
#pragma once

#include <chrono>
#include <limits>
#include <string>

#include <Eigen/Core>

#include "ocp/minimizers/box_constraints.h"
#include "ocp/objective/objective.h"
#include "ocp/minimizers/minimizer_options.h"
#include "ocp/solver_summary.h"

namespace ocp {

class MinimizerMonitor {
 public:
  // Checks the input and resets *summary; projects *c onto the bounds. Throws common::InputError
  // for invalid options, a c of the wrong size, or inconsistent bounds.
  // Sets the objective's deadline (Objective::SetDeadline) from time_limit_seconds, so that an
  // evaluation running past the limit stops; Finish and the destructor clear it.
  MinimizerMonitor(const MinimizerOptions& options, Objective* objective, Eigen::VectorXd* c,
                   SolverSummary* summary);
  ~MinimizerMonitor();
  MinimizerMonitor(const MinimizerMonitor&) = delete;
  MinimizerMonitor& operator=(const MinimizerMonitor&) = delete;

  const MinimizerOptions& options() const { return options_; }
  Objective* objective() { return objective_; }
  const BoxConstraints& box() const { return box_; }
  SolverSummary* summary() { return summary_; }

  // Objective::Evaluate, counted and timed; a non-finite cost or gradient is a failure too.
  // Once Cancelled(), fails at once without evaluating ("interrupted").
  bool Evaluate(const Eigen::VectorXd& c, double* cost, Eigen::VectorXd* gradient,
                std::string* error);
  // Objective::HessianVectorProduct, counted; false when the objective does not offer it.
  bool ObjectiveHessianVectorProduct(const Eigen::VectorXd& c, const Eigen::VectorXd& d,
                                     Eigen::VectorXd* Hd);
  bool EvaluationsLeft() const { return summary_->num_evaluations < options_.max_evaluations; }
  // Whether MinimizerOptions::cancel has been set.
  bool Cancelled() const {
    return options_.cancel && options_.cancel->load(std::memory_order_relaxed);
  }

  // sqrt(g_F^T G^-1 g_F), g_F = g without the binding set (box_constraints.h).
  double StationarityNorm(const Eigen::VectorXd& c, const Eigen::VectorXd& g) const;
  // The start every method shares: evaluates J and dJ/dc at c, records iteration 0 and returns
  // true; on failure finishes with kEvaluationFailure ("initial point: ...") and returns false.
  bool EvaluateInitialPoint(const Eigen::VectorXd& c, double* cost, Eigen::VectorXd* gradient,
                            double* gradient_norm);
  static double Relative(double norm, double cost);

  // Appends the record after filling iteration, counters and times; prints it and calls the
  // callback. The first call records the initial point (cost, gradient_norm set by the caller).
  void Record(IterationRecord record);

  // Checks before iteration k + 1: converged at the current point (gradient), max_iterations,
  // max_evaluations, time limit, cancel (kInterrupted). True (and the summary's termination set) when the solve ends.
  bool StopBeforeIteration(double cost, double gradient_norm);
  // Checks after an accepted step (the record just appended): gradient and cost tolerances
  // (kConverged), then progress (kNoProgress): a step that did not move c, or kMaxRises steps
  // that raised J (accepted because the rise was within line_search_cost_noise, i.e. the
  // values are noise) since the stationarity norm last halved. True when the solve ends.
  bool StopAfterStep(const IterationRecord& record);
  static constexpr int kMaxRises = 3;

  // Ends the solve: termination, message, final values, counters and times. A failure
  // (kEvaluationFailure, kLineSearchFailure) after an evaluation stopped at the deadline is
  // kTimeLimit, with that evaluation's message: the optimisers keep the last accepted point.
  // A failure after an evaluation refused because of cancel is kInterrupted.
  void Finish(TerminationType type, const std::string& message);

 private:
  double Seconds() const;

  // Runs before the members are built: the checks that must precede BoxConstraints.
  static const MinimizerOptions& Checked(const MinimizerOptions& options, Objective* objective,
                                      Eigen::VectorXd* c, SolverSummary* summary);

  MinimizerOptions options_;
  Objective* objective_;
  SolverSummary* summary_;
  BoxConstraints box_;
  EvaluationCounters counters_at_start_;
  std::chrono::steady_clock::time_point start_;
  double last_record_seconds_ = 0.0;
  double reference_gradient_norm_ = std::numeric_limits<double>::infinity();
  int rises_ = 0;
  bool has_deadline_ = false;
  std::string deadline_message_;  // of the evaluation the deadline stopped, if one did
  bool interrupted_ = false;      // an evaluation was refused because of cancel
  long evaluations_at_last_record_ = 0;
};

}  // namespace ocp
