// `dmoc_bench --catalogue`: the record of the acceptance item "every catalogue problem solves
// from its shipped file through `dmoc solve` with the J the core reports; `dmoc batch` over all
// of them with --jobs 2 gives the same J as one-by-one solves in at most 0.65x the wall time of
// --jobs 1". Writes bench/results/catalogue-solves.{json,md}.
//
//   solves  every problems/*.yaml (catalogue order), one after the other, as a user runs it:
//           `dmoc solve FILE --out DIR` in a child process (wall time and peak memory are the
//           child's). summary.json gives method, status, J, iterations, forward/backward
//           solves and the relative stationarity norm.
//   core    the same problem built in code (ocp::MakeCatalogueProblem on dae/catalogue_models,
//           no problem file), in a child (`dmoc_bench --case core`): J of its OcpObjective at
//           the control `dmoc solve` wrote (trajectory.csv at the grid nodes: the coefficients,
//           exactly), and, when the file's solve took at most core_solve_limit_seconds,
//           ocp::Solve of the code-built problem with the file's solver options from the
//           file's initial guess, its status and J.
//   ref     J* of docs/catalogue.md §6, or the reference solver's J (CH-2, CH-4), as the accuracy.
//   batch   `dmoc batch` of every file (catalogue order, the files' own settings) with --jobs 1
//           and --jobs 2: wall-time ratio, the best ratio two threads allow with these jobs
//           (max(longest, sum / 2) / sum), and J of every job against the other run and the
//           one-by-one solve. When the largest chains are in the set, the same again without
//           them ("rest"), since one long job bounds the --jobs 2 time by itself.
//   transcriptions (--transcriptions) one `dmoc batch --jobs 2` with every control file twice,
//           `--set solver.transcription=shooting` and `=collocation`: each file's J by both.
// Like every benchmark it compares and never fails: a failed solve is a row that says why.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace bench {

struct CatalogueOptions {
  std::string source_dir;  // repository root (problems/, git)
  std::string dmoc_path;   // the dmoc executable
  std::string self_path;   // this executable (the core cases)
  std::vector<std::string> only;  // file ids (empty: every problems/*.yaml)
  // solver.time_limit of every solve and batch job (--set); 0: the files' own (none).
  double solve_time_limit_seconds = 0.0;
  // A child (solve, core case, batch run) still running after this is killed.
  double timeout_seconds = 7200.0;
  // The core's own ocp::Solve only for files whose `dmoc solve` took at most this long.
  double core_solve_limit_seconds = 120.0;
  bool batch_all = true;   // the batch over every selected file
  bool batch_rest = true;  // and over those not in batch_exclude (when any of them is selected)
  std::vector<std::string> batch_exclude = {"ch-32", "ch-64"};
  // One more batch with every control file by both transcriptions (shooting, collocation).
  bool both_transcriptions = false;
};

nlohmann::json RunCatalogueSolves(const CatalogueOptions& options);
std::string CatalogueMarkdown(const nlohmann::json& results);

}  // namespace bench
