// The strongest collocation baseline of the bench (issue 16): Radau IIA collocation, 3 stages
// (degree 3, order 5), the control a variable at every collocation point, exact Jacobian and
// Hessian, IPOPT in full Newton mode: what OpenSim Moco or GPOPS-II set up, and what CasADi +
// IPOPT gives a user. It is the collocation reference of problems/reference
// (collocation_reference.h: minimal coordinates, no code shared with dae/ or ocp/) run at bench
// settings:
//   - uniform mesh of N intervals; initial guess u = 0 and the state on the straight line from
//     x0 to the target at rest (PD-2b, MP-3b; SM-1c, which has no target: the free motion).
//     On MP-3b this takes IPOPT 7 iterations at every N against 11-13 from the free swing
//     (the Hermite-Simpson baseline's guess), 21 against 35 ms of CPU at N = 25; on PD-2b and
//     SM-1c the guess makes no difference (docs/benchmarks.md §12);
//   - IPOPT: tol 1e-8, mu_strategy adaptive, MUMPS, print_level 0 (monotone and
//     nlp_scaling_max_gradient 3 measured no better).
// Timed is IpoptApplication::OptimizeTNLP (the NLP built before the clock starts).
//
// Problem ids: "sm-1c", "pd-2b", "mp-3b" (case does not matter); others, N < 1 or
// repetitions < 1 throw std::invalid_argument; an IPOPT failure is reported in the result.
#ifndef DMOC_BENCH_BASELINES_RADAU_BASELINE_H_
#define DMOC_BENCH_BASELINES_RADAU_BASELINE_H_

#include <string>
#include <vector>

namespace baselines {

struct RadauBaselineResult {
  int intervals = 0;
  double J = 0.0;            // the NLP's objective (Radau quadrature of the collocated J)
  double J_simulated = 0.0;  // its control re-simulated (RK4, 64 steps per interval)
  double seconds = 0.0;      // median wall time of one IPOPT solve over the timed repetitions
  std::vector<double> all_seconds;
  double cpu_seconds = 0.0;  // median process CPU time of one solve
  int iterations = 0;        // IPOPT iterations of one solve
  bool converged = false;
  std::string status;
};

// One untimed warm-up solve, then `repetitions` timed solves from the same initial guess.
RadauBaselineResult SolveRadauBaseline(const std::string& id, int N, int repetitions);

}  // namespace baselines

#endif  // DMOC_BENCH_BASELINES_RADAU_BASELINE_H_
