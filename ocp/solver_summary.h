// What ocp::Minimize did: how it ended, the iteration log, the costs and the counters (Ceres
// style). Non-convergence is reported here, never thrown.
#pragma once

#include <string>
#include <vector>

#include "ocp/collocation/collocation_report.h"
#include "ocp/minimizers/iteration_record.h"
#include "ocp/solver_options.h"

namespace ocp {

enum class TerminationType {
  // Relative stationarity norm <= gradient_tolerance, or |dJ| <= cost_tolerance * max(1, |J|).
  kConverged,
  // max_iterations or max_evaluations reached first.
  kNoConvergence,
  // No step along the search direction decreased J (sweep: omega halved sweep_max_halvings
  // times). The last accepted point is returned; often the gradient is too inexact to go on.
  kLineSearchFailure,
  // Objective::Evaluate failed at the initial point, or at every trial of a line search.
  kEvaluationFailure,
  // time_limit_seconds exceeded.
  kTimeLimit,
  // Steps no longer change c, or change J only within its noise while the stationarity norm
  // stays put: J and dJ/dc are not accurate enough for gradient_tolerance (tighten the
  // integration tolerances, or accept the point: it is the best found).
  kNoProgress,
  // Constrained methods: stopped with a constraint violation above constraint_tolerance (the
  // constraints cannot be met, or not from this start); the point returned is the least
  // violation found.
  kInfeasible,
  // MinimizerOptions::cancel was set: the solve stopped before its next evaluation.
  kInterrupted,
};

// One constraint functional at the returned point (constrained methods only).
struct ConstraintReport {
  std::string name;
  std::string kind;  // "terminal" | "path"
  // g at the returned point; of a path constraint its largest grid value (the smallest for a
  // lower bound alone), the multiplier the sum of its grid points' (~ the integral of the
  // multiplier density).
  double value = 0.0;
  int grid_points = 0;  // path: the number of grid points
  double lower = 0.0, upper = 0.0;  // -inf / +inf where unbounded; equal for an equality
  // nu in grad J + sum nu_k grad g_k = 0 (the active ones): dJ*/d(bound) = -nu; >= 0 at an
  // active upper bound, <= 0 at an active lower bound.
  double multiplier = 0.0;
  bool active = false;  // an equality, or a bound met within the minimiser's tolerance
};

const char* TerminationTypeName(TerminationType type);  // "CONVERGENCE", "NO_CONVERGENCE", ...

struct SolverSummary {
  Method method = Method::kLbfgs;
  TerminationType termination_type = TerminationType::kNoConvergence;
  std::string message;  // why the solve stopped, with the numbers that decided it

  int num_parameters = 0;
  bool bounded = false;  // some bound on c is finite

  // iterations[0] is the initial point; one record per accepted step after it.
  std::vector<IterationRecord> iterations;
  int num_iterations = 0;  // accepted steps

  // Costs and norms of the first and the last accepted point; NaN when no point was evaluated
  // (IsSolutionUsable() false), never a value that was not computed.
  double initial_cost = 0.0;
  double final_cost = 0.0;
  double initial_gradient_norm = 0.0;  // ||G^-1 g_F||_G, see IterationRecord
  double final_gradient_norm = 0.0;
  double final_relative_gradient_norm = 0.0;

  // Objective::Evaluate calls, of which with a gradient, and of which failed.
  long num_evaluations = 0;
  long num_gradient_evaluations = 0;
  long num_failed_evaluations = 0;
  // Hessian-vector products (Newton-CG): from the objective, or by differences of gradients
  // (then also counted in num_gradient_evaluations).
  long num_hessian_vector_products = 0;
  long num_cg_iterations = 0;
  // Difference of Objective::counters() over the solve.
  long forward_solves = 0;
  long backward_solves = 0;

  // Constrained methods: every constraint at the returned point, its largest violation.
  std::vector<ConstraintReport> constraints;
  double max_constraint_violation = 0.0;

  double total_time_seconds = 0.0;
  double evaluation_time_seconds = 0.0;  // inside Evaluate / HessianVectorProduct

  // transcription: collocation only (report.used): the NLP's J, size, mesh and costate estimate.
  collocation::CollocationReport collocation;

  // The returned c is the best accepted point (everything but an initial evaluation failure).
  bool IsSolutionUsable() const;
  // One line: method, termination, iterations, costs, evaluations, time.
  std::string BriefReport() const;
  // Problem size, the iteration table, costs, counters, timings and the termination message.
  std::string FullReport() const;
};

// The fixed-width live log, one line per IterationRecord:
//   iter      cost      cost_change  |gradient|   |step|     alpha    fwd    bwd    time
std::string FormatIterationHeader();
std::string FormatIterationLine(const IterationRecord& record);
// The iteration log as a solve prints it: the line of `record` on stdout, the header before it
// at iteration 0; flushed (a long solve is watched as it runs).
void PrintIterationLine(const IterationRecord& record);

}  // namespace ocp
