// The one entry point for an optimal control problem (docs/design.md §5):
//
//     Problem -> OcpObjective (forward + adjoint, integration tolerances from
//                options.integrator) -> ocp::Minimize (options.method) -> final forward and
//                backward solve on an output grid -> Solution.
//
// Continuation: the minimisation may run in up to three stages, each starting where the
// previous one stopped (SolverOptions, "Accuracy continuation"):
//   1. mesh continuation (UsesMeshContinuation): the problem on a coarse control grid
//      (CoarseProblem), at the loose tolerances if accuracy continuation is on, to
//      mesh_continuation_gradient_tolerance; its control is interpolated onto the requested
//      grid (ProlongCoefficients);
//   2. accuracy continuation (UsesAccuracyContinuation): the requested grid at the looser
//      tolerances of ContinuationStageOptions, to continuation_gradient_tolerance;
//   3. the requested grid and options (L-BFGS keeps its (s, y) memory from stage 2).
// Budgets (max_iterations, max_evaluations, time_limit_seconds) are shared. *summary describes
// the stages as one solve: one iteration log (a later stage's evaluation of its start is no
// iteration; that evaluation is counted in the next record), counters summed, the termination
// of the last stage run. Solution's integrator statistics and times cover all stages. The final
// solution is always simulated on the requested problem at options.integrator.
//
// A solve stopped by MinimizerOptions::cancel (kInterrupted) skips the final solve:
// solution->ok is false with message "interrupted", coefficients the last accepted point.
//
// Invalid problems or options throw common::InputError; everything that happens during the solve
// is reported in *summary (termination type, message) and solution->ok / message.
#pragma once

#include <vector>

#include "ocp/minimizers/lbfgs.h"
#include "ocp/problem/problem.h"
#include "ocp/solution.h"
#include "ocp/solver_options.h"
#include "ocp/solver_summary.h"

namespace ocp {

// The default output grid: 4 points per control interval (so every node is on it), at least
// 201 points, uniform on [t0, tf].
std::vector<double> DefaultOutputTimes(const Problem& problem);

void Solve(const SolverOptions& options, const Problem& problem, SolverSummary* summary,
           Solution* solution);

// Whether Solve runs the accuracy-continuation stage (any method): accuracy_continuation on,
// continuation_rtol > integrator.rtol, gradient_tolerance < continuation_gradient_tolerance,
// max_iterations > 0 and max_evaluations > 1.
bool UsesAccuracyContinuation(const SolverOptions& options);
// The options of the first stage: integrator.rtol = continuation_rtol, integrator.atol and
// line_search_cost_noise (at most 0.1) scaled by continuation_rtol / integrator.rtol,
// gradient_tolerance = continuation_gradient_tolerance.
SolverOptions ContinuationStageOptions(const SolverOptions& options);
// Whether Solve starts on a coarse grid: mesh_continuation_intervals > 0, at most half the
// problem's intervals (any method), no warm start (initial coefficients given
// that differ from Problem::InitialCoefficients),
// gradient_tolerance < mesh_continuation_gradient_tolerance, max_iterations > 0,
// max_evaluations > 1.
bool UsesMeshContinuation(const SolverOptions& options, const Problem& problem, bool warm_start);
// The problem on `intervals` control intervals (initial coefficients, if any, interpolated).
Problem CoarseProblem(const Problem& problem, int intervals);
// c of `from` as coefficients of `to` (the same model and horizon, another grid): the control
// sampled at to's interpolation points (ControlParameterization::Interpolate).
Eigen::VectorXd ProlongCoefficients(const Problem& from, const Eigen::VectorXd& c,
                                    const Problem& to);
// L-BFGS pairs of `from` as pairs of `to`: s prolonged as a control, y = dJ/dc as the L2
// gradient G^-1 y prolonged and mapped back, y_to = G_to P G_from^-1 y. For nested grids
// (P^T G_to P = G_from) s^T y is kept, so the coarse curvature model carries over to the
// coarse subspace of the fine grid and H0 = gamma G^-1 covers the rest.
LbfgsPairs ProlongPairs(const Problem& from, const LbfgsPairs& pairs, const Problem& to);
// With an explicit output grid (increasing, in [t0, tf]) and initial coefficients (empty: the
// problem's initial guess).
void Solve(const SolverOptions& options, const Problem& problem,
           const std::vector<double>& output_times, const Eigen::VectorXd& initial_coefficients,
           SolverSummary* summary, Solution* solution);

}  // namespace ocp
