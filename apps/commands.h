// The subcommands of dmoc (README, "The command line"). Each returns the process exit code:
//   0 success, 1 numerical failure (integration, optimiser), 2 invalid input (thrown as
//   common::InputError and reported by main as one line).
#pragma once

#include <cstdio>
#include <string>
#include <vector>

namespace apps {

constexpr int kExitOk = 0;
constexpr int kExitNumericalFailure = 1;
constexpr int kExitInputError = 2;

struct RunOptions {
  std::string file;
  std::vector<std::string> overrides;  // --set PATH=VALUE, in order
  std::string out;                     // output directory; empty: out/<problem name>
  bool plot = false;
  std::string plot_format;               // --format: png (when empty), pdf, svg
  std::vector<std::string> plot_columns;  // --columns: one figure of these instead of the four
  bool quiet = false;                  // no iteration log
  std::string controls;                // simulate: a control CSV instead of the initial guess
  std::string init;                    // solve: start from this summary.json's control
  bool gradient = false;               // check: also the adjoint gradient vs finite differences
  int threads = 0;                     // solve: threads it may use (0: the machine's cores)
};

int RunCheck(const RunOptions& options);
struct LoadedProblem;
// dmoc check on a loaded problem file (not a design file): the report on out, the error lines
// of a failed check on err; the exit code (kExitOk, kExitNumericalFailure). Throws
// common::InputError for an initial state that cannot be made consistent.
int CheckLoaded(const LoadedProblem& p, bool gradient, std::FILE* out, std::FILE* err);
int RunSimulate(const RunOptions& options);
int RunSolve(const RunOptions& options);
int RunReference(const RunOptions& options);
// With plot, one figure per column in DIR_A (compare_<column>.<format>): A (solid) over B
// (dashed), and A - B below; the named columns, or the first dozen when plot_columns is empty.
int RunCompare(const std::string& dir_a, const std::string& dir_b, bool plot,
               const std::vector<std::string>& plot_columns = {},
               const std::string& plot_format = "");

// dmoc design FILE (a design file, docs/mechanism-design.md).
struct DesignRunOptions {
  std::string file;
  std::vector<std::string> overrides;
  std::string out;  // default out/<design name>
  std::string method = "gradient_projection";  // or "ipopt"
  int max_iterations = 3000;
  bool quiet = false;
  bool plot = false;       // mechanism, constraints and forces figures (apps/design_plots.h)
  std::string format;      // with plot: png (default), pdf or svg
};
int RunDesign(const DesignRunOptions& options);
// dmoc check on a design file: the problem at its start design; with options.gradient every
// functional's adjoint gradient against central differences (exit 1 above 1e-5 relative).
int RunDesignCheck(const RunOptions& options);
// dmoc reference on a design file: the problem on the independent four-bar
// (problems/reference/four_bar.h) solved by IPOPT with central differences (apps/design_reference.cc).
int RunDesignReference(const RunOptions& options);

// dmoc batch (docs/batches.md); under mpirun every rank calls it (apps/batch_mpi.h).
struct BatchOptions {
  std::string manifest;
  int jobs = 1;            // threads of this process (of each rank under MPI)
  std::string out;
  bool quiet = false;
  std::string shard;       // "i/n": only the jobs of shard i of n (apps/batch_shard.h); empty: all
};
int RunBatch(const BatchOptions& options);
// dmoc batch --merge DIR... --out OUT: the rows and job directories of batches of one manifest
// (its shards) in one directory as the whole batch writes it; exit 1 when a job is missing or
// not ok, common::InputError for inputs of different manifests or with conflicting results.
int RunBatchMerge(const std::vector<std::string>& dirs, const std::string& out);

}  // namespace apps
