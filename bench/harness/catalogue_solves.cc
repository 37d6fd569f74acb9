#include "bench/harness/catalogue_solves.h"

#include <stdlib.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "apps/option_tables.h"
#include "bench/harness/bench_cases.h"
#include "bench/harness/child_process.h"
#include "bench/harness/machine_info.h"
#include "testing/catalogue_problems.h"

namespace bench {
namespace {

using Json = nlohmann::json;
namespace fs = std::filesystem;

const double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kTargetBatchRatio = 0.65;
// The reference solver covers chains up to this many links (problems/reference).
constexpr int kReferenceChainLinks = 4;

double Number(const Json& j, const char* key) {
  const auto it = j.find(key);
  return it != j.end() && it->is_number() ? it->get<double>() : kNan;
}

Json ReadJson(const std::string& path) {
  std::ifstream in(path);
  if (!in) return Json();
  try {
    Json j;
    in >> j;
    return j;
  } catch (...) {
    return Json();
  }
}

std::string Format(const char* format, double x) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, format, x);
  return buffer;
}

// Catalogue order: SM, PD, MP, then the chains by length; anything else after, by name.
std::pair<int, std::string> OrderKey(const std::string& id) {
  static const std::vector<std::string> families = {"sm-", "pd-", "mp-", "ch-"};
  for (size_t f = 0; f < families.size(); ++f) {
    if (id.rfind(families[f], 0) != 0) continue;
    if (families[f] == "ch-") {
      char digits[16];
      std::snprintf(digits, sizeof digits, "%08d", std::atoi(id.c_str() + 3));
      return {static_cast<int>(f), digits};
    }
    return {static_cast<int>(f), id};
  }
  return {static_cast<int>(families.size()), id};
}

std::vector<std::string> CatalogueFiles(const CatalogueOptions& o) {
  std::vector<std::string> ids;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(o.source_dir + "/problems", ec)) {
    if (entry.path().extension() != ".yaml") continue;
    const std::string id = entry.path().stem().string();
    if (o.only.empty() || std::find(o.only.begin(), o.only.end(), id) != o.only.end()) {
      ids.push_back(id);
    }
  }
  std::sort(ids.begin(), ids.end(),
            [](const std::string& a, const std::string& b) { return OrderKey(a) < OrderKey(b); });
  return ids;
}

// Absolute: a batch manifest's relative paths are relative to the manifest, in the work directory.
std::string FileOf(const CatalogueOptions& o, const std::string& id) {
  return fs::absolute(o.source_dir + "/problems/" + id + ".yaml").lexically_normal().string();
}

std::vector<std::string> TimeLimitSet(const CatalogueOptions& o) {
  if (o.solve_time_limit_seconds <= 0.0) return {};
  return {"--set", apps::SolverOverride("time_limit", Format("%.17g", o.solve_time_limit_seconds))};
}

// Why a child did not finish normally.
std::string ChildFailure(const ChildResult& r, const std::string& log) {
  const std::string why = r.timed_out ? "timed out"
                          : !r.started ? r.error
                          : r.exited   ? "exit code " + std::to_string(r.exit_code)
                                       : "killed by signal " + std::to_string(r.signal);
  return why + ": " + FileTail(log, 400);
}

// `dmoc solve FILE --out DIR` and its summary.json.
Json SolveRow(const CatalogueOptions& o, const std::string& work, const std::string& id) {
  const std::string dir = work + "/solve-" + id, log = work + "/solve-" + id + ".log";
  std::vector<std::string> argv = {o.dmoc_path, "solve", FileOf(o, id), "--out", dir};
  for (const std::string& a : TimeLimitSet(o)) argv.push_back(a);
  std::fprintf(stderr, "[solve] %-7s ", id.c_str());
  const ChildResult r = RunChild(argv, log, o.timeout_seconds);
  Json row;
  row["file"] = "problems/" + id + ".yaml";
  row["problem"] = CatalogueId(id);
  row["exit_code"] = r.exit_code;
  row["wall_seconds"] = r.wall_seconds;  // the child's, from exec to exit
  row["peak_rss_mb"] = r.max_rss_mb;
  row["summary_path"] = dir + "/summary.json";  // its control.coefficients: the core's point
  const Json s = ReadJson(dir + "/summary.json");
  // Exit 1 with a summary: the solve ended without converging; its outputs are complete.
  row["ok"] = r.started && r.exited && !r.timed_out && s.is_object();
  if (!row["ok"].get<bool>()) row["error"] = ChildFailure(r, log);
  if (s.is_object()) {
    for (const char* key : {"J", "J_running", "J_terminal", "converged", "stop_reason", "message",
                            "iterations", "forward_solves", "backward_solves", "gradient_norm",
                            "relative_gradient_norm", "max_constraint_violation", "solver",
                            "control", "integrator"}) {
      if (s.contains(key)) row[key] = s[key];
    }
    row["solve_seconds"] = Number(s, "wall_seconds");  // the solve itself, as dmoc reports it
  }
  std::fprintf(stderr, "%-15s %9.2f s  J = %.10g\n",
               s.is_object() ? s.value("stop_reason", "?").c_str() : "FAILED", r.wall_seconds,
               Number(s, "J"));
  return row;
}

// The core case in a child: J of the code-built problem at the solve's control (and its own
// solve when asked).
Json CoreRow(const CatalogueOptions& o, const std::string& work, const std::string& id,
             const std::string& controls, bool core_solve) {
  const std::string result = work + "/core-" + id + ".json", log = work + "/core-" + id + ".log";
  std::vector<std::string> argv = {o.self_path, "--case", "core", "--problem", id,
                                   "--source-dir", o.source_dir, "--result", result,
                                   "--repetitions", "1", "--warmup", "0"};
  if (!controls.empty()) {
    argv.push_back("--controls");
    argv.push_back(controls);
  }
  if (core_solve) argv.push_back("--core-solve");
  if (o.solve_time_limit_seconds > 0.0) {
    argv.push_back("--set");
    argv.push_back(apps::SolverOverride("time_limit", Format("%.17g", o.solve_time_limit_seconds)));
  }
  std::fprintf(stderr, "[core]  %-7s %s ", id.c_str(), core_solve ? "J(c*) + solve" : "J(c*)");
  const ChildResult r = RunChild(argv, log, o.timeout_seconds);
  Json j = ReadJson(result);
  if (!r.ok() || !j.is_object()) j = {{"ok", false}, {"error", ChildFailure(r, log)}};
  j["process_wall_seconds"] = r.wall_seconds;
  std::fprintf(stderr, "%s %9.2f s\n", j.value("ok", false) ? "ok" : "FAILED", r.wall_seconds);
  return j;
}

double ReferenceCost(const CatalogueOptions& o, const std::string& work, const std::string& id,
                     std::string* source) {
  const double catalogue = ocp::CatalogueReferenceCost(CatalogueId(id));
  if (std::isfinite(catalogue)) {
    *source = "docs/catalogue.md";
    return catalogue;
  }
  if (id.rfind("ch-", 0) != 0 || std::atoi(id.c_str() + 3) > kReferenceChainLinks) {
    *source = "";
    return kNan;
  }
  const std::string result = work + "/ref-" + id + ".json", log = work + "/ref-" + id + ".log";
  const ChildResult r = RunChild({o.self_path, "--case", "reference", "--problem", id,
                                  "--source-dir", o.source_dir, "--result", result,
                                  "--repetitions", "1", "--warmup", "0"},
                                 log, o.timeout_seconds);
  const Json j = ReadJson(result);
  if (!r.ok() || !j.value("ok", false)) {
    *source = "reference solver failed";
    return kNan;
  }
  *source = "reference solver";
  return Number(j, "J");
}

// J of every job of a finished batch directory by manifest line (DIR/jobs/<id>.json rows).
std::map<int, Json> BatchRows(const std::string& dir) {
  std::map<int, Json> rows;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir + "/jobs", ec)) {
    if (entry.path().extension() != ".json") continue;
    const Json row = ReadJson(entry.path().string());
    if (row.is_object() && row.contains("job")) rows[row["job"].get<int>()] = row;
  }
  return rows;
}

double RelativeDifference(double a, double b) {
  return std::abs(a - b) / std::max(1.0, std::abs(b));
}

// dmoc batch over `ids` with --jobs 1 and 2; J per job against the other run and against the
// one-by-one solves.
Json BatchComparison(const CatalogueOptions& o, const std::string& work, const std::string& name,
                     const std::vector<std::string>& ids, const std::map<std::string, double>& solo) {
  const std::string manifest = work + "/manifest-" + name + ".txt";
  {
    std::ofstream out(manifest);
    out << "# dmoc_bench --catalogue: every selected catalogue file, its own settings\n";
    for (const std::string& id : ids) {
      out << FileOf(o, id);
      if (o.solve_time_limit_seconds > 0.0) {
        out << " --set "
            << apps::SolverOverride("time_limit", Format("%.17g", o.solve_time_limit_seconds));
      }
      out << "\n";
    }
  }
  Json b;
  b["name"] = name;
  b["jobs"] = ids;
  b["target_ratio"] = kTargetBatchRatio;
  Json runs = Json::array();
  std::map<int, std::map<int, Json>> rows;
  for (int jobs : {1, 2}) {
    const std::string out = work + "/batch-" + name + "-" + std::to_string(jobs);
    const std::string log = out + ".log";
    const auto load = LoadAverage();
    std::fprintf(stderr, "[batch] %s --jobs %d (%zu jobs) ... ", name.c_str(), jobs, ids.size());
    const ChildResult r = RunChild(
        {o.dmoc_path, "batch", manifest, "--jobs", std::to_string(jobs), "--out", out}, log,
        o.timeout_seconds);
    rows[jobs] = BatchRows(out);
    double sum = 0.0, longest = 0.0;
    int with_j = 0;
    for (const auto& [job, row] : rows[jobs]) {
      const double t = Number(row, "wall_seconds");
      if (std::isfinite(t)) {
        sum += t;
        longest = std::max(longest, t);
      }
      if (std::isfinite(Number(row, "J"))) ++with_j;
    }
    const double cpu = r.user_seconds + r.system_seconds;
    // dmoc batch exits 1 when a job did not converge: the run counts when it ended by itself.
    const bool finished = r.started && r.exited && !r.timed_out;
    std::fprintf(stderr, "%s %.2f s\n", finished ? "done" : "FAILED", r.wall_seconds);
    Json run = {{"jobs", jobs},
                {"ok", finished && rows[jobs].size() == ids.size()},
                {"exit_code", r.exit_code},
                {"wall_seconds", r.wall_seconds},
                {"cpu_seconds", cpu},
                {"cores_used", r.wall_seconds > 0.0 ? cpu / r.wall_seconds : kNan},
                {"sum_job_seconds", sum},
                {"longest_job_seconds", longest},
                {"jobs_with_J", with_j},
                {"load_average_1min_before", load[0]},
                {"peak_rss_mb", r.max_rss_mb}};
    if (!run["ok"].get<bool>()) run["error"] = ChildFailure(r, log);
    runs.push_back(run);
  }
  b["runs"] = runs;
  const double w1 = runs[0]["wall_seconds"].get<double>(), w2 = runs[1]["wall_seconds"].get<double>();
  b["ratio"] = w1 > 0.0 ? w2 / w1 : kNan;
  const double sum1 = runs[0]["sum_job_seconds"].get<double>();
  b["ideal_ratio"] =
      sum1 > 0.0 ? std::max(runs[0]["longest_job_seconds"].get<double>(), 0.5 * sum1) / sum1 : kNan;
  // Per job: J of --jobs 1, --jobs 2, the one-by-one solve.
  Json per_job = Json::array();
  double max_12 = 0.0, max_solo = 0.0;
  int compared = 0;
  for (size_t k = 0; k < ids.size(); ++k) {
    // Batch jobs are numbered from 1 in manifest order.
    const int job = static_cast<int>(k) + 1;
    const double j1 = rows[1].count(job) ? Number(rows[1][job], "J") : kNan;
    const double j2 = rows[2].count(job) ? Number(rows[2][job], "J") : kNan;
    const auto it = solo.find(ids[k]);
    const double js = it != solo.end() ? it->second : kNan;
    Json pj = {{"file", ids[k]}, {"J_jobs1", j1}, {"J_jobs2", j2}, {"J_solve", js}};
    for (int jobs : {1, 2}) {
      if (rows[jobs].count(job)) {
        pj["status_jobs" + std::to_string(jobs)] = rows[jobs][job].value("status", "");
        pj["seconds_jobs" + std::to_string(jobs)] = Number(rows[jobs][job], "wall_seconds");
      }
    }
    if (std::isfinite(j1) && std::isfinite(j2) && std::isfinite(js)) {
      max_12 = std::max(max_12, RelativeDifference(j2, j1));
      max_solo = std::max({max_solo, RelativeDifference(j1, js), RelativeDifference(j2, js)});
      ++compared;
    }
    per_job.push_back(pj);
  }
  b["per_job"] = per_job;
  b["jobs_compared"] = compared;
  b["max_J_difference_jobs2_vs_jobs1"] = compared ? max_12 : kNan;  // relative, floor 1
  b["max_J_difference_vs_solve"] = compared ? max_solo : kNan;
  b["J_agrees"] = compared == static_cast<int>(ids.size()) && max_12 == 0.0 && max_solo == 0.0;
  return b;
}

// A design file (a top-level `design:` block) has no control transcription.
bool IsDesignFile(const CatalogueOptions& o, const std::string& id) {
  std::ifstream in(FileOf(o, id));
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("design:", 0) == 0) return true;
  }
  return false;
}

// One `dmoc batch --jobs 2` whose manifest holds every control file twice, with
// solver.transcription shooting and collocation: each file's J by both transcriptions (the
// collocation's re-simulated by IDAS, as summary.json reports it), side by side.
Json TranscriptionComparison(const CatalogueOptions& o, const std::string& work,
                             const std::vector<std::string>& ids) {
  static const char* const kTranscriptions[] = {"shooting", "collocation"};
  std::vector<std::string> files;
  for (const std::string& id : ids) {
    if (!IsDesignFile(o, id)) files.push_back(id);
  }
  const std::string manifest = work + "/manifest-transcriptions.txt";
  {
    std::ofstream out(manifest);
    out << "# dmoc_bench --catalogue --transcriptions: every control file by both transcriptions\n";
    for (const std::string& id : files) {
      for (const char* tr : kTranscriptions) {
        out << FileOf(o, id) << " --set " << apps::SolverOverride("transcription", tr);
        if (o.solve_time_limit_seconds > 0.0) {
          out << " --set "
              << apps::SolverOverride("time_limit", Format("%.17g", o.solve_time_limit_seconds));
        }
        out << "\n";
      }
    }
  }
  const std::string out = work + "/batch-transcriptions", log = out + ".log";
  std::fprintf(stderr, "[batch] both transcriptions --jobs 2 (%zu jobs) ... ", 2 * files.size());
  const ChildResult r = RunChild(
      {o.dmoc_path, "batch", manifest, "--jobs", "2", "--out", out}, log, o.timeout_seconds);
  std::fprintf(stderr, "%.2f s\n", r.wall_seconds);
  const std::map<int, Json> rows = BatchRows(out);
  Json per_file = Json::array();
  for (size_t k = 0; k < files.size(); ++k) {
    Json pf = {{"file", files[k]}};
    for (size_t m = 0; m < 2; ++m) {
      const int job = static_cast<int>(2 * k + m) + 1;  // jobs are numbered from 1
      const auto it = rows.find(job);
      const std::string tr = kTranscriptions[m];
      if (it == rows.end()) {
        pf["status_" + tr] = "no row";
        continue;
      }
      pf["J_" + tr] = Number(it->second, "J");
      pf["status_" + tr] = it->second.value("status", "");
      pf["seconds_" + tr] = Number(it->second, "wall_seconds");
      pf["iterations_" + tr] = Number(it->second, "iterations");
      if (it->second.contains("error")) pf["error_" + tr] = it->second["error"];
    }
    const double js = Number(pf, "J_shooting"), jc = Number(pf, "J_collocation");
    pf["J_difference"] = std::isfinite(js) && std::isfinite(jc) ? (jc - js) / std::max(1.0, std::abs(js))
                                                              : kNan;
    per_file.push_back(pf);
  }
  return {{"jobs", 2 * files.size()},
          {"exit_code", r.exit_code},
          {"wall_seconds", r.wall_seconds},
          {"per_file", per_file}};
}

}  // namespace

nlohmann::json RunCatalogueSolves(const CatalogueOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  char tmpl[] = "/tmp/dmoc_catalogue.XXXXXX";
  const char* made = mkdtemp(tmpl);
  const std::string work = made ? made : "/tmp";
  Json results;
  results["schema"] = "dmoc-catalogue-solves/1";
  Json meta = MachineInfo(o.source_dir);
  const auto load = LoadAverage();
  meta["load_average_start"] = {load[0], load[1], load[2]};
  meta["solve_time_limit_seconds"] = o.solve_time_limit_seconds > 0.0
                                         ? Json(o.solve_time_limit_seconds) : Json(nullptr);
  meta["core_solve_limit_seconds"] = o.core_solve_limit_seconds;
  meta["dmoc"] = o.dmoc_path;

  const std::vector<std::string> ids = CatalogueFiles(o);
  Json rows = Json::array();
  std::map<std::string, double> solo;
  for (const std::string& id : ids) {
    Json row = SolveRow(o, work, id);
    const double j = Number(row, "J");
    if (std::isfinite(j)) solo[id] = j;
    std::string source;
    row["J_ref"] = ReferenceCost(o, work, id, &source);
    row["J_ref_source"] = source;
    const double jr = Number(row, "J_ref");
    // Absolute where J* = 0 (SM-1a/1b, PD-2a, MP-3a), relative otherwise.
    row["J_error"] = std::isfinite(jr) ? (jr == 0.0 ? std::abs(j - jr) : std::abs(j - jr) / jr) : kNan;
    row["J_error_kind"] = jr == 0.0 ? "absolute" : "relative";
    if (std::isfinite(j)) {
      const bool core_solve = Number(row, "solve_seconds") <= o.core_solve_limit_seconds;
      const Json core = CoreRow(o, work, id, row["summary_path"].get<std::string>(), core_solve);
      row["core"] = core;
      row["J_core_at_controls_difference"] = RelativeDifference(Number(core, "J_core_at_controls"), j);
      row["J_file_at_controls_difference"] = RelativeDifference(Number(core, "J_file_at_controls"), j);
      if (core.contains("solve")) {
        row["J_core_solve_difference"] = RelativeDifference(Number(core["solve"], "J"), j);
      }
    }
    row.erase("summary_path");
    rows.push_back(row);
  }
  results["solves"] = rows;

  Json batches = Json::array();
  if (o.batch_all && !ids.empty()) batches.push_back(BatchComparison(o, work, "all", ids, solo));
  std::vector<std::string> rest;
  for (const std::string& id : ids) {
    if (std::find(o.batch_exclude.begin(), o.batch_exclude.end(), id) == o.batch_exclude.end())
      rest.push_back(id);
  }
  if (o.batch_rest && !rest.empty() && (rest.size() < ids.size() || !o.batch_all)) {
    batches.push_back(BatchComparison(o, work, "rest", rest, solo));
  }
  results["batches"] = batches;
  if (o.both_transcriptions && !ids.empty()) {
    results["transcriptions"] = TranscriptionComparison(o, work, ids);
  }

  const auto load_end = LoadAverage();
  meta["load_average_end"] = {load_end[0], load_end[1], load_end[2]};
  meta["total_seconds"] =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  results["meta"] = meta;
  std::error_code ec;
  if (work != "/tmp") fs::remove_all(work, ec);
  return results;
}

namespace {

std::string Cell(const Json& j, const char* key, const char* format) {
  const double x = Number(j, key);
  return std::isfinite(x) ? Format(format, x) : "–";
}

std::string OneLine(std::string s, size_t max = 300) {
  for (char& c : s)
    if (c == '\n' || c == '\r' || c == '|') c = ' ';
  if (s.size() > max) s = s.substr(0, max) + " ...";
  return s;
}

}  // namespace

std::string CatalogueMarkdown(const nlohmann::json& r) {
  std::ostringstream md;
  const Json& meta = r.value("meta", Json::object());
  md << "# Catalogue problems through `dmoc solve` and `dmoc batch`\n\n";
  md << "Generated by `dmoc_bench --catalogue` (bench/harness/catalogue_solves.h says what "
        "each column is).\n\n| | |\n|---|---|\n";
  md << "| machine | " << meta.value("cpu_model", "?") << ", " << meta.value("cores", 0)
     << " cores, " << Format("%.1f", Number(meta, "memory_gb")) << " GB |\n";
  md << "| compiler, build | " << meta.value("compiler", "?") << ", "
     << meta.value("build_type", "?") << " |\n";
  std::string rev = meta.contains("git_revision") && meta["git_revision"].is_string()
                        ? meta["git_revision"].get<std::string>().substr(0, 12) : "?";
  if (meta.value("git_dirty", false)) rev += " (dirty)";
  md << "| git revision | " << rev << " |\n";
  md << "| date (UTC) | " << meta.value("date_utc", "?") << " |\n";
  auto loads = [&](const char* key) {
    if (!meta.contains(key)) return std::string("?");
    std::string s;
    for (const Json& x : meta[key]) s += (s.empty() ? "" : " ") + Format("%.2f", x.get<double>());
    return s;
  };
  md << "| load average (1/5/15 min) | start " << loads("load_average_start") << ", end "
     << loads("load_average_end") << " |\n";
  md << "| solver.time_limit | "
     << (meta.contains("solve_time_limit_seconds") && meta["solve_time_limit_seconds"].is_number()
             ? Format("%.0f s on every solve and job", Number(meta, "solve_time_limit_seconds"))
             : std::string("the files' own (none)"))
     << " |\n";
  md << "| total run time | " << Format("%.0f s", Number(meta, "total_seconds")) << " |\n\n";

  md << "## `dmoc solve FILE --out DIR`, one file at a time\n\n"
        "rel. stat. = relative stationarity norm ||G^-1 g||_G / max(1, |J|) at the end (what "
        "gradient_tolerance is compared with). fwd/bwd include the final simulation. wall = "
        "the process, start to exit. J core(c*) = J of the problem built in code "
        "(ocp::MakeCatalogueProblem, no file) at the control the solve wrote, relative to the "
        "solve's J (floor 1); core solve = ocp::Solve of the code-built problem with the file's "
        "options from the file's initial guess (only where the file's solve took at most "
        << Format("%.0f", Number(meta, "core_solve_limit_seconds"))
        << " s). err J = against J* of docs/catalogue.md or the reference solver (CH-2, CH-4): "
           "relative, absolute where J* = 0; it contains the discretisation error of the "
           "file's control and the integration error.\n\n";
  md << "| file | method | tol | status | J | rel. stat. | iter | fwd/bwd | wall [s] | peak [MB] "
        "| J core(c*) | core solve: status, J diff | err J |\n";
  md << "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  std::vector<std::string> notes;
  for (const Json& s : r.value("solves", Json::array())) {
    const Json solver = s.value("solver", Json::object());
    md << "| " << s.value("file", "") << " | " << solver.value("method", "–") << " | "
       << Cell(solver, "gradient_tolerance", "%.0e") << " | " << s.value("stop_reason", "FAILED")
       << " | " << Cell(s, "J", "%.10g") << " | " << Cell(s, "relative_gradient_norm", "%.1e")
       << " | " << (s.contains("iterations") ? std::to_string(s["iterations"].get<int>()) : "–")
       << " | "
       << (s.contains("forward_solves")
               ? std::to_string(s["forward_solves"].get<long>()) + "/" +
                     std::to_string(s["backward_solves"].get<long>())
               : "–")
       << " | " << Cell(s, "wall_seconds", "%.1f") << " | " << Cell(s, "peak_rss_mb", "%.0f")
       << " | " << Cell(s, "J_core_at_controls_difference", "%.1e") << " | ";
    if (s.contains("core") && s["core"].contains("solve")) {
      const Json& cs = s["core"]["solve"];
      md << cs.value("termination", "?") << ", " << Cell(s, "J_core_solve_difference", "%.1e");
    } else {
      md << "not run";
    }
    md << " | " << Cell(s, "J_error", "%.1e") << (s.value("J_error_kind", "") == "absolute" &&
                                                      std::isfinite(Number(s, "J_error"))
                                                  ? " abs" : "")
       << " |\n";
    if (!s.value("converged", false)) {
      notes.push_back(s.value("file", "") + ": " +
                      OneLine(s.contains("message") ? s.value("message", "")
                                                    : s.value("error", "")));
    }
    if (s.contains("core") && !s["core"].value("ok", false)) {
      notes.push_back(s.value("file", "") + " core case: " + OneLine(s["core"].value("error", "") +
                      s["core"].value("J_core_at_controls_error", "")));
    }
  }
  md << "\n";
  for (const std::string& n : notes) md << "- " << n << "\n";
  if (!notes.empty()) md << "\n";

  for (const Json& b : r.value("batches", Json::array())) {
    md << "## `dmoc batch` over " << (b.value("name", "") == "all" ? "every file above" : "the rest")
       << ": --jobs 1 and --jobs 2\n\nJobs (manifest order):";
    for (const Json& id : b["jobs"]) md << " " << id.get<std::string>();
    md << ". cores used = CPU / wall of the batch process.\n\n";
    md << "| --jobs | wall [s] | CPU [s] | cores used | jobs' own times: sum / longest [s] | "
          "jobs with J | load before |\n|---|---|---|---|---|---|---|\n";
    for (const Json& run : b["runs"]) {
      md << "| " << run["jobs"].get<int>() << " | " << Cell(run, "wall_seconds", "%.1f") << " | "
         << Cell(run, "cpu_seconds", "%.1f") << " | " << Cell(run, "cores_used", "%.2f") << " | "
         << Cell(run, "sum_job_seconds", "%.1f") << " / " << Cell(run, "longest_job_seconds", "%.1f")
         << " | " << run.value("jobs_with_J", 0) << " | "
         << Cell(run, "load_average_1min_before", "%.2f") << " |\n";
    }
    md << "\n- wall time ratio --jobs 2 / --jobs 1: **" << Cell(b, "ratio", "%.2f")
       << "** (target <= " << Cell(b, "target_ratio", "%.2f")
       << "; the best two threads can do with these jobs if each runs on one, "
          "max(longest, sum / 2) / sum: "
       << Cell(b, "ideal_ratio", "%.2f") << ")\n";
    md << "- J of " << b.value("jobs_compared", 0) << " of " << b["jobs"].size()
       << " jobs in both runs and in the one-by-one solves: largest relative difference --jobs 2 "
          "vs --jobs 1 "
       << Cell(b, "max_J_difference_jobs2_vs_jobs1", "%.1e") << ", batch vs `dmoc solve` "
       << Cell(b, "max_J_difference_vs_solve", "%.1e") << ": "
       << (b.value("J_agrees", false) ? "identical" : "NOT identical") << "\n";
    for (const Json& run : b["runs"]) {
      if (run.contains("error")) {
        md << "- --jobs " << run["jobs"].get<int>() << ": " << OneLine(run.value("error", ""))
           << "\n";
      }
    }
    md << "\n";
  }
  if (r.contains("transcriptions")) {
    const Json& tc = r["transcriptions"];
    md << "## Both transcriptions per file: one `dmoc batch --jobs 2`\n\nEvery control file twice, "
          "with `--set solver.transcription=shooting` and `=collocation` (the lifted "
          "transcription's J is the one IDAS re-simulates at its control). diff = (J collocation "
          "- J shooting) / max(1, |J shooting|). Batch wall time "
       << Cell(tc, "wall_seconds", "%.1f") << " s.\n\n";
    md << "| file | shooting: status, J, iter, s | collocation: status, J, iter, s | diff |\n"
          "|---|---|---|---|\n";
    std::vector<std::string> errors;
    for (const Json& pf : tc.value("per_file", Json::array())) {
      md << "| " << pf.value("file", "");
      for (const char* tr : {"shooting", "collocation"}) {
        const std::string t = tr;
        md << " | " << pf.value("status_" + t, "") << ", " << Cell(pf, ("J_" + t).c_str(), "%.10g")
           << ", " << Cell(pf, ("iterations_" + t).c_str(), "%.0f") << ", "
           << Cell(pf, ("seconds_" + t).c_str(), "%.1f");
        if (pf.contains("error_" + t) && pf["error_" + t].is_string() &&
            !pf["error_" + t].get<std::string>().empty()) {
          errors.push_back(pf.value("file", "") + " (" + t + "): " +
                           OneLine(pf["error_" + t].get<std::string>()));
        }
      }
      md << " | " << Cell(pf, "J_difference", "%.1e") << " |\n";
    }
    md << "\n";
    for (const std::string& e : errors) md << "- " << e << "\n";
    if (!errors.empty()) md << "\n";
  }
  return md.str();
}

}  // namespace bench
