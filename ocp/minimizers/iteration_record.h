// One line of the optimiser's iteration log (SolverSummary::iterations, the live log and the
// user callback of MinimizerOptions). Iteration 0 is the initial point.
#pragma once

namespace ocp {

struct IterationRecord {
  int iteration = 0;
  double cost = 0.0;            // J after the iteration
  double cost_change = 0.0;     // J before minus J after (> 0: decrease)
  // Stationarity norm ||G^-1 g_F||_G = sqrt(g_F^T G^-1 g_F): the L2 norm of the control-space
  // gradient, with the components held at a bound by the gradient removed (g_F, see
  // box_constraints.h). Absolute; relative_gradient_norm divides it by max(1, |J|).
  double gradient_norm = 0.0;
  double relative_gradient_norm = 0.0;
  // max_k |c_k(after) - c_k(before)|: for nodal bases (piecewise constant/linear) the largest
  // change of the control value, independent of the number of intervals.
  double step_norm = 0.0;
  double step_size = 0.0;       // line-search step alpha (sweep: the relaxation omega)
  int evaluations = 0;          // Objective::Evaluate calls during this iteration
  int inner_iterations = 0;     // Newton-CG: CG iterations; others: line-search trials
  long forward_solves = 0;      // cumulative since the start of the solve
  long backward_solves = 0;     // cumulative since the start of the solve
  double iteration_time_seconds = 0.0;
  double cumulative_time_seconds = 0.0;
};

}  // namespace ocp
