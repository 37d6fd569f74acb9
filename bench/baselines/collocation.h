// The direct-collocation baseline that dmoc's solve times are measured against.
//
// What users of the field run for these problems: direct collocation in minimal coordinates,
// solved by IPOPT with exact sparse derivatives (what CasADi + IPOPT gives). Here:
//   - control piecewise constant on N equal intervals,
//   - state by separated Hermite-Simpson collocation per interval (hermite_simpson_nlp.h),
//     running cost by the matching Simpson rule, J = h(x(tf)) + 1/2 int r dt,
//   - exact sparse constraint Jacobian and exact Hessian of the Lagrangian (dual numbers),
//   - initial guess u = 0 and the free swing (RK4) at every collocation point,
//   - IPOPT: tol 1e-8, mu_strategy adaptive, MUMPS, nlp_scaling_max_gradient 3, print_level 0.
// The dynamics are written here from the catalogue in minimal coordinates (pendulum_model.h,
// arm_model.h); nothing is shared with dae/, ocp/ or problems/.
//
// Problem ids: "pd-2b", "mp-3b" (docs/catalogue.md; case does not matter). Unknown ids and N < 1 or
// repetitions < 1 throw std::invalid_argument; an IPOPT failure is reported in
// BaselineResult::status.
#ifndef DMOC_BENCH_BASELINES_COLLOCATION_H_
#define DMOC_BENCH_BASELINES_COLLOCATION_H_

#include <string>
#include <vector>

namespace baselines {

struct BaselineResult {
  double J = 0.0;        // NLP objective at the solution: the collocated, Simpson-integrated J
  double seconds = 0.0;  // median wall time of one IPOPT solve over the timed repetitions
  int iterations = 0;    // IPOPT iterations of one solve
  std::vector<double> t;  // the grid t_0 = 0 < ... < t_N = tf (N + 1 values)
  std::vector<double> u;  // u[k * nu + j]: control j on [t_k, t_k+1) (N * nu values)

  int nu = 0;
  bool converged = false;   // IPOPT returned Solve_Succeeded
  std::string status;       // IPOPT's return status, by name
  double J_reference = 0.0;  // J* of the catalogue (docs/catalogue.md §6)
  std::vector<double> all_seconds;  // wall time of every timed repetition
  double cpu_seconds = 0.0;  // median process CPU time of one solve (less sensitive to load)
};

struct CollocationOptions {
  double tol = 1e-8;                     // IPOPT tol (scaled NLP error)
  std::string mu_strategy = "adaptive";  // IPOPT mu_strategy
  std::string linear_solver = "mumps";   // what the Debian build of IPOPT 3.11 has
  // Objective scaled so that its largest initial gradient entry is at most this (IPOPT
  // nlp_scaling_max_gradient, default 100). 3 from a sweep of MP-3b over N = 40..400: 13.7 IPOPT
  // iterations on average and always the J* extremal, against 16.7 and once (N = 180) the
  // wrong extremal with 100; PD-2b takes 4 instead of 5 iterations, J moves by < 1e-10.
  double nlp_scaling_max_gradient = 3.0;
  int max_iter = 500;
  int print_level = 0;
  std::string derivative_test = "none";  // IPOPT derivative_test: "second-order" checks all
  std::string options_file;  // IPOPT options file read after the above ("": none, not ipopt.opt)
};

// Solves problem id with N control intervals: one untimed warm-up solve, then `repetitions`
// timed solves (each from the same initial guess, so every solve is identical). Timed is
// IpoptApplication::OptimizeTNLP on an NLP object built once, as a CasADi user reuses a solver.
BaselineResult SolveCollocation(const std::string& id, int N, int repetitions);
BaselineResult SolveCollocation(const std::string& id, int N, int repetitions,
                                const CollocationOptions& options);

// J of a piecewise-constant control (layout as BaselineResult::u) by re-simulating the minimal
// model with RK4 at 64 steps per interval: what the control really costs, independent of the
// collocation error (it cannot be below J*).
double SimulatedCost(const std::string& id, const std::vector<double>& u, int N);

// J* of the catalogue for id.
double ReferenceCost(const std::string& id);

}  // namespace baselines

#endif  // DMOC_BENCH_BASELINES_COLLOCATION_H_
