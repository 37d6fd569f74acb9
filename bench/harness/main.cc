// dmoc_bench: the benchmark harness (bench/README.md). Three modes:
//   dmoc_bench [--quick] [--json F] [--markdown F] ...   runs every case, each in a child
//                                                       process, and writes the results
//   dmoc_bench --catalogue [--only IDS] [--batch MODE]   every shipped file through dmoc solve
//              [--transcriptions]                       and dmoc batch (catalogue_solves.h)
//   dmoc_bench --case KIND --problem ID ... --result F   one case (what the children run)
// Benchmarks compare, they never pass or fail: the exit code is 0 whenever results were
// written, whatever they say.
#include <cstdio>
#include <exception>
#include <fstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "bench/harness/bench_cases.h"
#include "bench/harness/bench_driver.h"
#include "bench/harness/catalogue_solves.h"
#include "bench/harness/child_process.h"
#include "bench/harness/markdown_report.h"

#ifndef DMOC_BENCH_SOURCE_DIR
#define DMOC_BENCH_SOURCE_DIR "."
#endif
#ifndef DMOC_BENCH_DMOC_PATH
#define DMOC_BENCH_DMOC_PATH ""
#endif

namespace {

// Written next to the target and renamed over it, so a results file is never half written.
bool WriteAtomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp);
    if (!out) return false;
    out << text;
    if (!out) return false;
  }
  return std::rename(tmp.c_str(), path.c_str()) == 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"dmoc_bench: catalogue accuracy and cost, baselines, chain scaling, batch speed-up"};
  bench::DriverOptions driver;
  driver.source_dir = DMOC_BENCH_SOURCE_DIR;
  driver.dmoc_path = DMOC_BENCH_DMOC_PATH;
  std::string json_path = "bench/results/latest.json", markdown_path = "bench/results/latest.md";
  std::string render;
  std::vector<std::string> skip;
  app.add_flag("--quick", driver.quick, "smoke run: 1 repetition, no warm-up, a subset of cases");
  app.add_option("--json", json_path, "results file (JSON)");
  app.add_option("--markdown", markdown_path, "results table (Markdown)");
  app.add_option("--source-dir", driver.source_dir, "repository root (problems/, git)");
  app.add_option("--dmoc", driver.dmoc_path, "dmoc executable for the batch section");
  app.add_option("--repetitions", driver.repetitions, "timed repetitions (median reported)")
      ->check(CLI::PositiveNumber);
  app.add_option("--budget", driver.budget_seconds,
                 "seconds per timed quantity of a case; repetitions are cut to fit");
  app.add_option("--timeout", driver.case_timeout_seconds, "seconds before a case is killed");
  app.add_option("--solve-time-limit", driver.solve_time_limit_seconds,
                 "the optimiser's time limit in every solve case [s]");
  app.add_option("--only", driver.only, "only these problem ids (e.g. pd-2b ch-8)");
  app.add_option("--skip", skip, "sections to leave out: accuracy baselines radau scaling batch");
  app.add_option("--render", render, "only re-render the Markdown of an existing results JSON");
  // --catalogue: every shipped file through `dmoc solve` and `dmoc batch` (catalogue_solves.h).
  bool catalogue = false;
  bench::CatalogueOptions cat;
  std::string batch_mode = "both";
  app.add_flag("--catalogue", catalogue,
               "every problems/*.yaml through dmoc solve, the core, and dmoc batch (--jobs 1, 2): "
               "bench/results/catalogue-solves.{json,md}");
  app.add_option("--core-solve-limit", cat.core_solve_limit_seconds,
                 "catalogue: the core's own solve only where dmoc solve took at most this [s]");
  app.add_option("--batch", batch_mode, "catalogue: all | rest | both | none")
      ->check(CLI::IsMember({"all", "rest", "both", "none"}));
  app.add_option("--batch-exclude", cat.batch_exclude,
                 "catalogue: file ids left out of the 'rest' batch (default ch-32 ch-64)");
  app.add_flag("--transcriptions", cat.both_transcriptions,
               "catalogue: one more dmoc batch with every control file by both transcriptions "
               "(shooting, collocation), J per file side by side");

  bench::CaseOptions one;
  std::string result_path;
  app.add_option("--case", one.kind, "run one case in this process: solve reference gradient baseline radau");
  app.add_option("--problem", one.problem, "case: problem file id (pd-2b)");
  app.add_option("--method", one.method, "case: lbfgs sweep newton-cg");
  app.add_option("--intervals", one.intervals, "case: control intervals (0: the file's)");
  app.add_option("--warmup", one.warmup, "case: untimed runs first");
  app.add_option("--time-limit", one.time_limit_seconds, "case: the optimiser's time limit [s]");
  app.add_option("--controls", one.controls, "case core: the solve's summary.json (its coefficients) or a CSV on the nodes, whose control is evaluated");
  app.add_flag("--core-solve", one.core_solve, "case core: also the core's own solve");
  app.add_option("--result", result_path, "case: where to write its JSON");
  app.add_option("--set", one.overrides, "case: a further override PATH=VALUE of the problem file")
      ->take_all()
      ->allow_extra_args(false);
  CLI11_PARSE(app, argc, argv);

  try {
    if (!one.kind.empty()) {
      one.repetitions = driver.repetitions;
      one.budget_seconds = driver.budget_seconds;
      one.source_dir = driver.source_dir;
      const nlohmann::json j = bench::RunCase(one);
      if (result_path.empty()) {
        std::printf("%s\n", j.dump(2).c_str());
        return 0;
      }
      return WriteAtomically(result_path, j.dump()) ? 0 : 1;
    }
    if (catalogue) {
      cat.source_dir = driver.source_dir;
      cat.dmoc_path = driver.dmoc_path;
      cat.self_path = bench::SelfExecutable();
      cat.only = driver.only;
      // The catalogue's solves run to the files' own limits unless --solve-time-limit is given.
      if (app.count("--solve-time-limit")) cat.solve_time_limit_seconds = driver.solve_time_limit_seconds;
      if (app.count("--timeout")) cat.timeout_seconds = driver.case_timeout_seconds;
      cat.batch_all = batch_mode == "all" || batch_mode == "both";
      cat.batch_rest = batch_mode == "rest" || batch_mode == "both";
      if (!app.count("--json")) json_path = "bench/results/catalogue-solves.json";
      if (!app.count("--markdown")) markdown_path = "bench/results/catalogue-solves.md";
      if (!render.empty()) {
        std::ifstream in(render);
        nlohmann::json results;
        in >> results;
        return WriteAtomically(markdown_path, bench::CatalogueMarkdown(results)) ? 0 : 1;
      }
      const nlohmann::json results = bench::RunCatalogueSolves(cat);
      const bool ok = WriteAtomically(json_path, results.dump(1) + "\n") &&
                      WriteAtomically(markdown_path, bench::CatalogueMarkdown(results));
      std::fprintf(stderr, "dmoc_bench: %s %s and %s\n", ok ? "wrote" : "could not write",
                   json_path.c_str(), markdown_path.c_str());
      return ok ? 0 : 1;
    }
    if (!render.empty()) {
      std::ifstream in(render);
      nlohmann::json results;
      in >> results;
      return WriteAtomically(markdown_path, bench::MarkdownReport(results)) ? 0 : 1;
    }
    for (const std::string& s : skip) {
      if (s == "accuracy") driver.accuracy = false;
      else if (s == "baselines") driver.baselines = false;
      else if (s == "radau") driver.radau = false;
      else if (s == "scaling") driver.scaling = false;
      else if (s == "batch") driver.batch = false;
      else {
        std::fprintf(stderr, "error: --skip %s: not a section (accuracy baselines radau scaling batch)\n",
                     s.c_str());
        return 2;
      }
    }
    // The quick run is a smoke test of the harness; the batch speed-up needs the full jobs.
    if (driver.quick) driver.batch = false;
    driver.self_path = bench::SelfExecutable();
    const nlohmann::json results = bench::RunBenchmarks(driver);
    const bool ok = WriteAtomically(json_path, results.dump(1) + "\n") &&
                    WriteAtomically(markdown_path, bench::MarkdownReport(results));
    std::fprintf(stderr, "dmoc_bench: %s %s and %s\n", ok ? "wrote" : "could not write",
                 json_path.c_str(), markdown_path.c_str());
    return ok ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
}
