// The one entry point for an optimal control problem (DESIGN.md 2.4):
//
//     Problem -> OcpObjective (forward + adjoint, integration tolerances from
//                options.integrator) -> ocp::Minimize (options.method) -> final forward and
//                backward solve on an output grid -> Solution.
//
// With accuracy continuation (SolverOptions::accuracy_continuation, UsesAccuracyContinuation)
// the minimisation runs in two stages: first on an OcpObjective at the looser tolerances of
// ContinuationStageOptions until the relative stationarity norm reaches
// continuation_gradient_tolerance, then on the requested one from that point (L-BFGS keeps its
// (s, y) memory). *summary then describes both stages as one solve: one iteration log (the
// second stage's re-evaluation of its start is no iteration; its evaluation is counted in the
// next record), counters summed, the termination of the last stage. The final solution is
// always simulated at options.integrator.
//
// Invalid problems or options throw dae::InputError; everything that happens during the solve
// is reported in *summary (termination type, message) and solution->ok / message.
#pragma once

#include <vector>

#include "ocp/problem.h"
#include "ocp/solution.h"
#include "ocp/solver_options.h"
#include "ocp/solver_summary.h"

namespace ocp {

// The default output grid: 4 points per control interval (so every node is on it), at least
// 201 points, uniform on [t0, tf].
std::vector<double> DefaultOutputTimes(const Problem& problem);

void Solve(const SolverOptions& options, const Problem& problem, SolverSummary* summary,
           Solution* solution);

// Whether Solve runs the two stages: accuracy_continuation on, method L-BFGS or Newton-CG,
// continuation_rtol > integrator.rtol, gradient_tolerance < continuation_gradient_tolerance,
// max_iterations > 0 and max_evaluations > 1.
bool UsesAccuracyContinuation(const SolverOptions& options);
// The options of the first stage: integrator.rtol = continuation_rtol, integrator.atol and
// line_search_cost_noise (at most 0.1) scaled by continuation_rtol / integrator.rtol,
// gradient_tolerance = continuation_gradient_tolerance.
SolverOptions ContinuationStageOptions(const SolverOptions& options);
// With an explicit output grid (increasing, in [t0, tf]) and initial coefficients (empty: the
// problem's initial guess).
void Solve(const SolverOptions& options, const Problem& problem,
           const std::vector<double>& output_times, const Eigen::VectorXd& initial_coefficients,
           SolverSummary* summary, Solution* solution);

}  // namespace ocp
