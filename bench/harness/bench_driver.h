// The whole benchmark run: plans the cases, runs each in a child process (bench_cases.h) one
// after the other (never two at once: they would time each other), and assembles the results.
//
// Sections of the results (JSON; markdown_report.h renders them):
//   meta      machine, compiler, build type, git revision, date, load average at start and end
//   accuracy  every catalogue problem x every method (L-BFGS, sweep, Newton-CG): J against the
//             reference solver's J, max |u - u_ref| on the control grid, iterations, forward and
//             backward solves, median solve time, solve time / one forward simulation, peak
//             memory; the reference solver's own time beside it
//   baselines Hermite-Simpson + IPOPT (PD-2b, N = 100; MP-3b, N = 200) against dmoc's L-BFGS
//             on the same number of intervals: J errors against J* and dmoc time / IPOPT time
//   radau_baseline  Radau IIA collocation + IPOPT with the control at the collocation points
//             (SM-1c, PD-2b, MP-3b): the smallest N of a ladder reaching 1e-6 in J (NLP and
//             re-simulated), its time, and dmoc's L-BFGS time to 1e-6 beside it
//   scaling   CH-N (N = 2 .. 64, 100 intervals): time per gradient evaluation against N, its
//             log-log slope, peak memory of CH-64 (targets < 300 MB and slope <= 1.1 are
//             reported beside the numbers, never asserted)
//   batch     `dmoc batch` of catalogue jobs with --jobs 1 and --jobs 2: wall-time ratio
//             (target <= 0.65) and the largest difference of J between the two runs
// Benchmarks compare, they never pass or fail: a failed case is a row that says why.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace bench {

struct DriverOptions {
  bool quick = false;        // 1 repetition, no warm-up, a subset of the cases
  std::string source_dir;    // repository root (problems/, git)
  std::string dmoc_path;     // the dmoc executable (batch section); "" or missing: skipped
  std::string self_path;     // this executable, re-run with --case
  int repetitions = 5;       // timed repetitions per quantity (median reported)
  double budget_seconds = 20.0;         // per timed quantity of one case (repetitions cut)
  // A child taking longer is killed (its row says so). The optimiser checks its time limit
  // only between iterations, and one sweep iteration can take minutes (halvings of omega on
  // controls the integrator crawls through).
  double case_timeout_seconds = 120.0;
  double solve_time_limit_seconds = 60.0;  // the optimiser's time limit in every solve case
  // Sections to run.
  bool accuracy = true, baselines = true, radau = true, scaling = true, batch = true;
  // Only problems whose file id is in this list (empty: all of the section's).
  std::vector<std::string> only;
};

nlohmann::json RunBenchmarks(const DriverOptions& options);

}  // namespace bench
