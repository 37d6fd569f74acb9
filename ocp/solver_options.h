// Options of ocp::Solve (Ceres style: one struct with documented defaults, checked by IsValid).
// Three parts with their own structs: the minimiser's (MinimizerOptions, the base, all that
// ocp::Minimize reads), the continuation stages' (ContinuationOptions, read by ocp::Solve only)
// and the integrator's (`integrator`, read by the objective that integrates). The problem file's
// `solver:` section sets all three (apps/option_tables.h).
#pragma once

#include <string>

#include "dae/integrator_options.h"
#include "ocp/collocation/collocation_options.h"
#include "ocp/minimizers/minimizer_options.h"
#include "ocp/thread_budget.h"

namespace ocp {

// The stages ocp::Solve may run before the requested accuracy (solve.h).
struct ContinuationOptions {
  // ---- Accuracy continuation (ocp::Solve; every method) -----------------------------------
  // Far from the optimum a step needs far less accuracy than the final iterations: ocp::Solve
  // first minimises an objective integrated at rtol = continuation_rtol (atol scaled by the same
  // factor, so atol / rtol stays that of `integrator`; line_search_cost_noise too) until the
  // relative stationarity norm falls to continuation_gradient_tolerance (or that stage stops on
  // its own: noise floor, line-search failure), then continues from that point with
  // `integrator`, within what is left of max_iterations, max_evaluations and
  // time_limit_seconds. L-BFGS keeps its memory across the switch. Off when
  // continuation_rtol <= integrator.rtol or gradient_tolerance >= the stage's tolerance. Most
  // iterations then run at the loose tolerance, where a gradient costs about half, and J ends
  // the same (tests/ocp/continuation_test.cc; docs/design.md §5.6).
  bool accuracy_continuation = true;
  double continuation_rtol = 1e-5;
  double continuation_gradient_tolerance = 1e-3;
  // Mesh continuation (ocp::Solve, same methods): before anything else, minimise the problem on
  // mesh_continuation_intervals control intervals (same kind and bounds; at the loose stage's
  // tolerances when accuracy_continuation is on) until the relative stationarity norm is
  // mesh_continuation_gradient_tolerance, and start the requested grid from that control
  // interpolated. Far from the optimum the coarse control captures the large moves at a
  // fraction of the cost (an evaluation on 10 intervals costs a few of 100's: every interval
  // restarts the integrator). Off when 0, when 2 * mesh_continuation_intervals exceeds the
  // problem's intervals, when ocp::Solve is given initial coefficients other than the
  // problem's own initial guess (a warm start is already better than a coarse solution), or when gradient_tolerance is not below the coarse one.
  int mesh_continuation_intervals = 10;
  double mesh_continuation_gradient_tolerance = 1e-4;

  bool IsValid(std::string* error) const;

 protected:
  bool Validate(const char* owner, std::string* error) const;
};

struct SolverOptions : MinimizerOptions, ContinuationOptions, TranscriptionOptions {
  // ---- Threads --------------------------------------------------------------------------------
  // Threads ocp::Solve may borrow beside its own (not owned; null: none): the Gauss-Newton
  // model's backward solves split across a free one (thread_budget.h). The result does not
  // depend on it, only the wall time.
  ThreadBudget* thread_budget = nullptr;

  // ---- Integration ----------------------------------------------------------------------------
  // Tolerances of the forward and backward solves behind each evaluation; an optimiser asked
  // for 1e-6 in J needs integration tolerances around 1e-9 (docs/design.md §4.5). Used by the
  // problem that builds the Objective; the optimisers themselves do not read it.
  dae::IntegratorOptions integrator;

  // True when every option is in range; otherwise false with *error naming the option and value
  // ("SolverOptions.<name> = <value>: <requirement>").
  bool IsValid(std::string* error) const;
};

}  // namespace ocp
