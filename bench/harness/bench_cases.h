// One benchmark case, run inside a child process (`dmoc_bench --case KIND ...`) so that its peak
// memory and any crash are its own. Problems are the shipped files problems/<id>.yaml, loaded
// through the apps library exactly as `dmoc solve` / `dmoc simulate` load them.
//
// Kinds and what they measure (times are wall clock, steady_clock; a warm-up run first, then
// the timed repetitions, cut down to fit budget_seconds when one run is slow; the median is
// the number reported and every repetition is kept):
//   solve      apps::SolveLoaded with solver.method = method (what `dmoc solve` runs: objective,
//              optimiser, final simulation); J, iterations, forward/backward solves, the control
//              on the control grid; and ONE forward simulation (apps::Simulate of the file's
//              initial guess: same parameterisation, same tolerances) and one gradient
//              evaluation (ocp::OcpObjective::Evaluate, forward + backward) for the ratios.
//   reference  problems::SolveReference of the catalogue problem (minimal coordinates,
//              Pontryagin, multiple shooting), its J and u on the same control grid.
//   gradient   one gradient evaluation (forward + backward) and one forward solve of
//              ocp::OcpObjective at the initial guess (the scaling curve on CH-N).
//   core       the problem built in code (ocp::MakeCatalogueProblem) with the file's control
//              grid and solver options, no problem file: J of its objective at the control of
//              a CSV (`controls`, a trajectory.csv of `dmoc solve`), and with core_solve its own
//              ocp::Solve from the file's initial guess (catalogue_solves.h).
//   baseline   baselines::SolveCollocation (Hermite-Simpson + IPOPT, minimal coordinates) with
//              `intervals` piecewise-constant intervals (only when built with IPOPT).
//   radau      baselines::SolveRadauBaseline (Radau IIA degree 3 + IPOPT, control at the
//              collocation points, minimal coordinates) on `intervals` intervals (with IPOPT).
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace bench {

struct CaseOptions {
  std::string kind;        // "solve" | "reference" | "gradient" | "core" | "baseline" | "radau"
  std::string problem;     // file id: "pd-2b", "ch-16"
  std::string method;      // solve: "lbfgs" | "sweep" | "newton-cg"
  int intervals = 0;       // control intervals; 0: the file's
  int repetitions = 5;     // timed repetitions (before the budget cut)
  int warmup = 1;          // untimed runs first
  double budget_seconds = 20.0;  // timed repetitions of one quantity are cut to fit this
  std::string source_dir;  // the repository (problems/ is read from there)
  std::vector<std::string> overrides;  // further --set PATH=VALUE, after intervals and method
  // solve: the optimiser's wall-clock limit (solver.time_limit; termination TIME_LIMIT); 0: the
  // file's. Keeps a method that crawls (the sweep on CH-4) from taking the whole run.
  double time_limit_seconds = 0.0;
  // core: the CSV whose control columns at the grid nodes are the coefficients to evaluate,
  // and whether to run the core's own solve as well.
  std::string controls;
  bool core_solve = false;
};

// The problem file of a case.
std::string ProblemFile(const CaseOptions& options);
// "pd-2b" -> "PD-2b" (the ids of docs/catalogue.md and of the reference solver).
std::string CatalogueId(const std::string& file_id);

// Runs the case and returns its results as JSON ("ok": false with "error" on failure; invalid
// input throws common::InputError).
nlohmann::json RunCase(const CaseOptions& options);

// Whether this build has the collocation baseline (IPOPT found at configure time).
bool BaselineAvailable();
// Whether this build has the Radau baseline (IPOPT and problems/reference's collocation).
bool RadauAvailable();

}  // namespace bench
