// Writing one run's outputs into its directory: trajectory.csv, then summary.json (last, so a
// summary.json means the run's outputs are complete), then the plots when asked for. Every file
// is written atomically (outputs.h).
#pragma once

#include <cmath>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "apps/loaded_problem.h"
#include "apps/outputs.h"
#include "ocp/solver_summary.h"
#include "apps/plot.h"
#include "ocp/collocation/collocation_report.h"

namespace apps {

// What the optimiser (or the command) says about the run, for summary.json.
struct RunInfo {
  std::string command;      // "solve", "simulate", "reference"
  bool converged = false;
  std::string stop_reason;  // "CONVERGENCE", "NO_CONVERGENCE", ..., "SIMULATION"
  std::string message;
  int iterations = 0;
  long forward_solves = 0;
  long backward_solves = 0;
  double gradient_norm = std::nan("");  // NaN: not computed (written as null)
  // ||G^-1 g||_G / max(1, |J|), what gradient_tolerance is compared with (solve only).
  double relative_gradient_norm = std::nan("");
  double wall_seconds = 0.0;
  int threads = 1;  // solve: the thread budget it ran with (summary.json "solver.threads")
  // solve: the optimal control's coefficients (summary.json "control.coefficients", layout of
  // ocp::ControlParameterization: c[k nu + j] is coefficient k of input j). The trajectory's
  // samples of u determine them only for the piecewise kinds, not for the cubic spline.
  Eigen::VectorXd coefficients;
  // solve with constraints: each at the returned point with its multiplier (summary.json
  // "constraints").
  std::vector<ocp::ConstraintReport> constraints;
  // solve with transcription: collocation: the NLP's J, size, mesh and costate check
  // (summary.json "collocation"); used == false otherwise.
  ocp::collocation::CollocationReport collocation;
  // A free final time and the design variables at the solution (docs/free-time-and-codesign.md):
  // summary.json "tf" and "variables" (NaN / empty: none).
  double tf = std::nan("");
  std::vector<std::pair<std::string, double>> variables;
  // A free tf: the free-final-time condition on the result (ocp::FreeTimeCondition,
  // ocp/objective/hamiltonian.h), summary.json "free_final_time" (NaN: not computed).
  double hamiltonian_tf = std::nan("");
  double free_time_residual = std::nan("");
  double free_time_relative = std::nan("");
  double hamiltonian_relative_spread = std::nan("");
  // The problem the solution solves when it is not the file's at its start (design variables,
  // a free tf): its constraints give trajectory.csv's constraint columns. Null: p.problem.
  std::shared_ptr<const ocp::Problem> solved_problem;
};

// One column "constraint.<name>" per constraint of the problem: g along the trajectory (a
// terminal constraint's function at every output time; its value at tf is the constrained one).
ExtraColumns ConstraintColumns(const ocp::Problem& problem, const dae::Trajectory& trajectory);

// The summary as JSON (also what batch reads back). "integrator" holds every integrator option
// of the file after --set (keys of option_tables.h) and the run's step counts; a solve also
// records the minimiser's and the continuation's options ("solver", same keys as the file's
// `solver:` section) and its threads.
nlohmann::json MakeSummary(const LoadedProblem& p, const SimulationResult& sim,
                           const RunInfo& info);

// Creates `dir`, writes trajectory.csv and summary.json, and the figures when
// figures.enabled. Returns the list of files written (for the final message).
std::vector<std::string> WriteRunOutputs(const std::string& dir, const LoadedProblem& p,
                                         const SimulationResult& sim, const RunInfo& info,
                                         const FigureOptions& figures);

// `out`, or when it is empty the command's default: out/<problem name> plus `suffix`, which
// the commands choose so that they never share a directory (solve: none, simulate:
// "-simulate", reference: "-reference").
std::string OutputDirectory(const std::string& out, const LoadedProblem& p,
                            const std::string& suffix = "");

}  // namespace apps
