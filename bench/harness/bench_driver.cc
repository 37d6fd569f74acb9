#include "bench/harness/bench_driver.h"

#include <stdlib.h>
#include <unistd.h>

#include <cstring>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "apps/option_tables.h"
#include "bench/harness/bench_cases.h"
#include "bench/harness/child_process.h"
#include "bench/harness/machine_info.h"
#include "bench/harness/statistics.h"
#include "testing/catalogue_problems.h"

namespace bench {
namespace {

using Json = nlohmann::json;
namespace fs = std::filesystem;

const double kNan = std::numeric_limits<double>::quiet_NaN();

// The catalogue problems of the accuracy table: every problem with a reference (the reference
// covers chains up to CH-4). CH-4 costs about three minutes (L-BFGS 20 s, Newton-CG 40 s, the
// sweep past its time limit); larger chains are in the scaling section only.
const std::vector<std::string> kAccuracyProblems = {"sm-1a", "sm-1b", "sm-1c", "pd-2a",
                                                    "pd-2b", "mp-3a", "mp-3b", "ch-2", "ch-4"};
const std::vector<std::string> kQuickAccuracyProblems = {"sm-1c", "pd-2b"};
const std::vector<std::string> kMethods = {"lbfgs", "sweep", "newton-cg"};
const std::vector<std::string> kQuickMethods = {"lbfgs"};
const std::vector<int> kChainLinks = {2, 4, 8, 16, 32, 64};
const std::vector<int> kQuickChainLinks = {2, 4, 8};
constexpr int kScalingIntervals = 100;
// Settings a failed scaling point is measured with again, in turn: the same formulation at a
// 10x looser tolerance, then the index-3 formulation.
// (The solver paths come from apps::SolverOverride, which checks each key against the option
// tables, so a renamed option stops the bench at once instead of being ignored.)
const std::vector<std::string> kFallbacks = {apps::SolverOverride("integrator.rtol", "1e-8"),
                                             apps::SolverOverride("integrator.formulation", "index3")};
// The baseline comparisons: PD-2b with N = 100, MP-3b with N = 200 (the collocation grids).
const std::vector<std::pair<std::string, int>> kBaselines = {{"pd-2b", 100}, {"mp-3b", 200}};
const std::vector<std::pair<std::string, int>> kQuickBaselines = {{"pd-2b", 100}};
// dmoc a second time beside IPOPT, at settings for a target accuracy of 1e-6 in J
// instead of the file's (which aim at u to 1e-6 of the reference over the whole horizon):
// the spline on 20 intervals, stationarity 1e-5 (J - J* ~ (s |J|)^2 / 2 mu), rtol 1e-7. Chosen
// by trial solves; the run measures the J error they reach (docs/benchmarks.md §7).
const std::vector<std::string> kJAccuracySettings = {
    "control.intervals=20", apps::SolverOverride("gradient_tolerance", "1e-5"),
    apps::SolverOverride("integrator.rtol", "1e-7"), apps::SolverOverride("integrator.atol", "1e-9")};
// PD-2b's 20 intervals are already the coarse grid's size: no mesh continuation stage.
const std::map<std::string, std::vector<std::string>> kJAccuracyExtra = {
    {"pd-2b", {apps::SolverOverride("mesh_continuation_intervals", "0")}}};
// The Radau baseline's problems, its ladder of uniform meshes and the J accuracy it must reach.
const std::vector<std::string> kRadauProblems = {"sm-1c", "pd-2b", "mp-3b"};
const std::vector<int> kRadauLadder = {5, 10, 15, 20, 25, 30, 40, 60, 80};
constexpr double kRadauTarget = 1e-6;
// Targets reported beside the numbers (never asserted).
constexpr double kTargetChainMemoryMb = 300.0;
constexpr double kTargetGradientSlope = 1.1;
constexpr double kTargetBatchRatio = 0.65;
// J of catalogue problems with J* = 0 is compared absolutely.
constexpr double kZeroCost = 1e-12;

class Runner {
 public:
  explicit Runner(const DriverOptions& o) : o_(o) {
    char tmpl[] = "/tmp/dmoc_bench.XXXXXX";
    const char* dir = mkdtemp(tmpl);
    work_dir_ = dir != nullptr ? dir : "/tmp";
  }
  ~Runner() {
    std::error_code ec;
    if (work_dir_ != "/tmp") fs::remove_all(work_dir_, ec);
  }
  const std::string& work_dir() const { return work_dir_; }

  CaseOptions Case(const std::string& kind, const std::string& problem,
                   const std::string& method = "", int intervals = 0) const {
    CaseOptions c;
    c.kind = kind;
    c.problem = problem;
    c.method = method;
    c.intervals = intervals;
    c.repetitions = o_.quick ? 1 : o_.repetitions;
    c.warmup = o_.quick ? 0 : 1;
    c.budget_seconds = o_.budget_seconds;
    c.source_dir = o_.source_dir;
    if (kind == "solve") c.time_limit_seconds = o_.solve_time_limit_seconds;
    return c;
  }

  // Runs the case in a child; its JSON plus "process" (peak memory, wall time of the child).
  Json Run(const CaseOptions& c) {
    ++count_;
    std::string label = c.kind + " " + c.problem;
    if (!c.method.empty()) label += " " + c.method;
    if (c.intervals > 0) label += " N=" + std::to_string(c.intervals);
    const std::string stem = work_dir_ + "/case" + std::to_string(count_);
    const std::string result_file = stem + ".json", log_file = stem + ".log";
    std::vector<std::string> argv = {o_.self_path,   "--case",        c.kind,
                                     "--problem",    c.problem,       "--intervals",
                                     std::to_string(c.intervals),     "--repetitions",
                                     std::to_string(c.repetitions),   "--warmup",
                                     std::to_string(c.warmup),        "--budget",
                                     std::to_string(c.budget_seconds), "--source-dir",
                                     c.source_dir,   "--result",      result_file,
                                     "--time-limit", std::to_string(c.time_limit_seconds)};
    if (!c.method.empty()) {
      argv.push_back("--method");
      argv.push_back(c.method);
    }
    for (const std::string& set : c.overrides) {
      argv.push_back("--set");
      argv.push_back(set);
      label += " " + set.substr(set.rfind('.') + 1);
    }
    std::fprintf(stderr, "[%3d] %-34s ", count_, label.c_str());
    const ChildResult child = RunChild(argv, log_file, o_.case_timeout_seconds);
    Json j;
    std::ifstream in(result_file);
    if (child.ok() && in) {
      try {
        in >> j;
      } catch (const std::exception& e) {
        j = {{"ok", false}, {"error", std::string("unreadable result: ") + e.what()}};
      }
    } else {
      char limit[32];
      std::snprintf(limit, sizeof limit, "%.0f", o_.case_timeout_seconds);
      std::string why = child.timed_out ? std::string("timed out after ") + limit + " s"
                        : !child.started ? child.error
                        : child.exited   ? "exit code " + std::to_string(child.exit_code)
                                         : "killed by signal " + std::to_string(child.signal) +
                                             " (" + strsignal(child.signal) + ")";
      j = {{"ok", false}, {"error", why + ": " + FileTail(log_file, 600)}};
    }
    if (!j.contains("kind")) j["kind"] = c.kind;
    if (!j.contains("problem")) j["problem"] = c.problem;
    if (!j.contains("method") && !c.method.empty()) j["method"] = c.method;
    j["overrides"] = c.overrides;
    j["process"] = {{"peak_rss_mb", child.max_rss_mb},
                    {"wall_seconds", child.wall_seconds},
                    {"user_seconds", child.user_seconds},
                    {"system_seconds", child.system_seconds},
                    {"timed_out", child.timed_out}};
    const bool ok = j.value("ok", false);
    std::fprintf(stderr, "%s %7.2f s, %6.1f MB\n", ok ? "ok    " : "FAILED", child.wall_seconds,
                 child.max_rss_mb);
    return j;
  }

  // A plain command (dmoc batch) in a child, stdout/stderr to a log.
  ChildResult RunCommand(const std::vector<std::string>& argv, const std::string& name) {
    const std::string log = work_dir_ + "/" + name + ".log";
    return RunChild(argv, log, o_.case_timeout_seconds);
  }

 private:
  const DriverOptions& o_;
  std::string work_dir_;
  int count_ = 0;
};

bool Selected(const DriverOptions& o, const std::string& id) {
  return o.only.empty() || std::find(o.only.begin(), o.only.end(), id) != o.only.end();
}

double Number(const Json& j, const char* key) {
  const auto it = j.find(key);
  return it != j.end() && it->is_number() ? it->get<double>() : kNan;
}

double MedianOf(const Json& j, const char* key) {
  const auto it = j.find(key);
  if (it == j.end() || !it->is_object()) return kNan;
  return Number(*it, "median");
}

double PeakMb(const Json& j) { return j.contains("process") ? Number(j["process"], "peak_rss_mb") : kNan; }

// max |u - u_ref| over inputs and the common grid; NaN when the grids differ.
double MaxControlError(const Json& solve, const Json& ref) {
  if (!solve.contains("u") || !ref.contains("u") || !solve.contains("t") || !ref.contains("t"))
    return kNan;
  const auto t = solve["t"].get<std::vector<double>>();
  const auto tr = ref["t"].get<std::vector<double>>();
  const auto u = solve["u"].get<std::vector<std::vector<double>>>();
  const auto ur = ref["u"].get<std::vector<std::vector<double>>>();
  if (t.size() != tr.size() || u.size() != ur.size()) return kNan;
  for (size_t k = 0; k < t.size(); ++k)
    if (std::abs(t[k] - tr[k]) > 1e-12) return kNan;
  double e = 0.0;
  for (size_t i = 0; i < u.size(); ++i) {
    if (u[i].size() != t.size() || ur[i].size() != t.size()) return kNan;
    for (size_t k = 0; k < t.size(); ++k) e = std::max(e, std::abs(u[i][k] - ur[i][k]));
  }
  return e;
}

// |J - J_ref| / |J_ref|, or absolute where J_ref = 0; sets *kind.
double CostError(double j, double j_ref, double j_catalogue, std::string* kind) {
  const bool absolute = j_catalogue == 0.0 || std::abs(j_ref) < kZeroCost;
  *kind = absolute ? "absolute" : "relative";
  return absolute ? std::abs(j - j_ref) : std::abs(j - j_ref) / std::abs(j_ref);
}

// The solve row of the accuracy table, without the bulky trajectories.
Json AccuracyRow(const std::string& id, const Json& solve, const Json& ref) {
  Json row;
  row["problem"] = CatalogueId(id);
  row["method"] = solve.value("method", "");
  row["ok"] = solve.value("ok", false);
  if (!row["ok"].get<bool>()) row["error"] = solve.value("error", "");
  const double j_catalogue = ocp::CatalogueReferenceCost(CatalogueId(id));
  const double j_ref = ref.value("ok", false) ? Number(ref, "J") : kNan;  // {} : no reference
  const double j = Number(solve, "J");
  std::string kind;
  row["J"] = j;
  row["J_ref"] = j_ref;
  row["J_catalogue"] = j_catalogue;
  row["J_error"] = CostError(j, j_ref, j_catalogue, &kind);
  row["J_error_kind"] = kind;
  row["u_max_error"] = MaxControlError(solve, ref);
  for (const char* key : {"converged", "termination", "message", "iterations", "forward_solves",
                          "backward_solves", "gradient_norm", "J_spread_over_runs",
                          "max_constraint_violation", "size"}) {
    if (solve.contains(key)) row[key] = solve[key];
  }
  const double t_solve = MedianOf(solve, "solve_seconds");
  const double t_sim = MedianOf(solve, "simulation_seconds");
  row["solve_seconds"] = t_solve;
  row["solve_seconds_all"] = solve.contains("solve_seconds") ? solve["solve_seconds"]["all"] : Json();
  row["solve_cpu_seconds"] =
      solve.contains("solve_seconds") ? Number(solve["solve_seconds"], "cpu_median") : kNan;
  row["solve_warmup_counted"] =
      solve.contains("solve_seconds") && solve["solve_seconds"].value("warmup_counted", false);
  row["simulation_seconds"] = t_sim;
  row["solve_over_simulation"] = t_solve / t_sim;
  if (solve.contains("objective")) {
    const Json& obj = solve["objective"];
    row["forward_solve_seconds"] = MedianOf(obj, "forward_seconds");
    row["gradient_seconds"] = MedianOf(obj, "gradient_seconds");
  }
  row["peak_rss_mb"] = PeakMb(solve);
  row["reference_seconds"] = MedianOf(ref, "seconds");
  row["reference_peak_rss_mb"] = PeakMb(ref);
  row["solve_over_reference"] = t_solve / MedianOf(ref, "seconds");
  return row;
}

Json AccuracySection(const DriverOptions& o, Runner* runner) {
  Json rows = Json::array(), refs = Json::array();
  const auto& ids = o.quick ? kQuickAccuracyProblems : kAccuracyProblems;
  const auto& methods = o.quick ? kQuickMethods : kMethods;
  for (const std::string& id : ids) {
    if (!Selected(o, id)) continue;
    const Json ref = runner->Run(runner->Case("reference", id));
    Json ref_row = {{"problem", CatalogueId(id)},
                    {"ok", ref.value("ok", false)},
                    {"J", Number(ref, "J")},
                    {"J_catalogue", ocp::CatalogueReferenceCost(CatalogueId(id))},
                    {"seconds", MedianOf(ref, "seconds")},
                    {"seconds_all", ref.contains("seconds") ? ref["seconds"]["all"] : Json()},
                    {"newton_iterations", ref.value("newton_iterations", 0)},
                    {"peak_rss_mb", PeakMb(ref)}};
    if (ref.contains("error")) ref_row["error"] = ref["error"];
    refs.push_back(ref_row);
    for (const std::string& m : methods) {
      rows.push_back(AccuracyRow(id, runner->Run(runner->Case("solve", id, m)), ref));
    }
  }
  return {{"rows", rows}, {"references", refs}};
}

std::string Join(const std::vector<std::string>& parts) {
  std::string text;
  for (const std::string& p : parts) text += (text.empty() ? "" : ", ") + p;
  return text;
}

// One line of the IPOPT comparison: a dmoc solve (an AccuracyRow) beside the baseline run.
Json BaselineRow(const std::string& id, int n, const Json& base, const Json& dmoc,
                 const std::string& settings) {
  const double j_star = ocp::CatalogueReferenceCost(CatalogueId(id));
  Json row;
  row["dmoc_settings"] = settings;
  row["problem"] = CatalogueId(id);
  row["intervals"] = n;
  row["J_star"] = j_star;
  row["baseline_ok"] = base.value("ok", false);
  if (base.contains("error")) row["baseline_error"] = base["error"];
  row["baseline_J"] = Number(base, "J");
  row["baseline_J_error"] = std::abs(Number(base, "J") - j_star) / j_star;
  row["baseline_J_simulated"] = Number(base, "J_simulated");
  row["baseline_J_simulated_error"] = std::abs(Number(base, "J_simulated") - j_star) / j_star;
  row["baseline_seconds"] = MedianOf(base, "seconds");
  row["baseline_seconds_all"] = base.contains("seconds") ? base["seconds"]["all"] : Json();
  row["baseline_cpu_seconds"] = Number(base, "cpu_seconds");
  row["baseline_iterations"] = base.value("ipopt_iterations", 0);
  row["baseline_peak_rss_mb"] = PeakMb(base);
  row["dmoc_ok"] = dmoc.value("ok", false);
  if (dmoc.contains("error")) row["dmoc_error"] = dmoc["error"];
  row["dmoc_control"] = dmoc.contains("size") ? dmoc["size"].value("control", "") + ", " +
                                                    std::to_string(dmoc["size"].value("intervals", 0))
                                              : "";
  row["dmoc_J"] = Number(dmoc, "J");
  row["dmoc_J_error"] = std::abs(Number(dmoc, "J") - j_star) / j_star;
  row["dmoc_iterations"] = dmoc.value("iterations", 0);
  row["dmoc_termination"] = dmoc.value("termination", "");
  row["dmoc_seconds"] = Number(dmoc, "solve_seconds");
  row["dmoc_cpu_seconds"] = Number(dmoc, "solve_cpu_seconds");
  row["dmoc_seconds_all"] = dmoc.value("solve_seconds_all", Json());
  row["dmoc_peak_rss_mb"] = Number(dmoc, "peak_rss_mb");
  row["dmoc_over_baseline"] = Number(dmoc, "solve_seconds") / MedianOf(base, "seconds");
  row["dmoc_forward_solves"] = dmoc.value("forward_solves", 0);
  row["dmoc_solve_over_simulation"] = Number(dmoc, "solve_over_simulation");
  return row;
}

// dmoc's L-BFGS solve with the overrides for J to 1e-6 (kJAccuracySettings), and its label.
CaseOptions JAccuracyCase(const std::string& id, const Runner& runner) {
  CaseOptions fast_case = runner.Case("solve", id, "lbfgs");
  fast_case.overrides = kJAccuracySettings;
  if (kJAccuracyExtra.count(id)) {
    const auto& extra = kJAccuracyExtra.at(id);
    fast_case.overrides.insert(fast_case.overrides.end(), extra.begin(), extra.end());
  }
  return fast_case;
}
std::string JAccuracyLabel(const CaseOptions& c) { return "for J to 1e-6: " + Join(c.overrides); }

Json BaselineSection(const DriverOptions& o, Runner* runner, const Json& accuracy) {
  Json rows = Json::array();
  if (!BaselineAvailable()) {
    return {{"available", false}, {"reason", "built without IPOPT (coinor-libipopt-dev)"},
            {"rows", rows}};
  }
  for (const auto& [id, n] : o.quick ? kQuickBaselines : kBaselines) {
    if (!Selected(o, id)) continue;
    const Json base = runner->Run(runner->Case("baseline", id, "", n));
    // dmoc as the file ships (L-BFGS, the file's control and tolerances, whatever its N): the
    // comparison is of accuracy in J against time, and the file's cubic spline needs fewer
    // intervals than IPOPT's piecewise-constant control. The row of the accuracy table, else
    // one more solve.
    Json dmoc;
    for (const Json& r : accuracy.value("rows", Json::array())) {
      if (r.value("problem", "") == CatalogueId(id) && r.value("method", "") == "lbfgs") dmoc = r;
    }
    if (dmoc.is_null()) {
      dmoc = AccuracyRow(id, runner->Run(runner->Case("solve", id, "lbfgs")), Json::object());
    }
    const CaseOptions fast_case = JAccuracyCase(id, *runner);
    const Json fast = AccuracyRow(id, runner->Run(fast_case), Json::object());
    rows.push_back(BaselineRow(id, n, base, dmoc, "file as shipped"));
    rows.push_back(BaselineRow(id, n, base, fast, JAccuracyLabel(fast_case)));
  }
  return {{"available", true}, {"rows", rows}};
}

// The Radau baseline (control at the collocation points; bench/baselines/radau_baseline.h):
// for each problem the smallest N of kRadauLadder at which both the NLP's J and the
// re-simulated J are within kRadauTarget of J*, every N tried on the way kept as a row; beside
// it dmoc's L-BFGS time to the same accuracy (the "for J to 1e-6" solve of section 2, run here
// where section 2 has none) and section 2's Hermite-Simpson baseline where it ran.
Json RadauRow(const std::string& id, int n, const Json& r) {
  const double j_star = ocp::CatalogueReferenceCost(CatalogueId(id));
  Json row;
  row["problem"] = CatalogueId(id);
  row["intervals"] = n;
  row["ok"] = r.value("ok", false);
  if (r.contains("error")) row["error"] = r["error"];
  row["J"] = Number(r, "J");
  row["J_error"] = std::abs(Number(r, "J") - j_star) / j_star;
  row["J_simulated"] = Number(r, "J_simulated");
  row["J_simulated_error"] = std::abs(Number(r, "J_simulated") - j_star) / j_star;
  row["seconds"] = MedianOf(r, "seconds");
  row["seconds_all"] = r.contains("seconds") ? r["seconds"]["all"] : Json();
  row["cpu_seconds"] = Number(r, "cpu_seconds");
  row["iterations"] = r.value("ipopt_iterations", 0);
  row["peak_rss_mb"] = PeakMb(r);
  return row;
}

Json RadauSection(const DriverOptions& o, Runner* runner, const Json& baselines) {
  Json rows = Json::array(), summary = Json::array();
  if (!RadauAvailable()) {
    return {{"available", false}, {"reason", "built without IPOPT (coinor-libipopt-dev)"},
            {"rows", rows}, {"summary", summary}};
  }
  const std::vector<std::string> ids =
      o.quick ? std::vector<std::string>{"pd-2b"} : kRadauProblems;
  for (const std::string& id : ids) {
    if (!Selected(o, id)) continue;
    Json reached;
    for (int n : kRadauLadder) {
      const Json row = RadauRow(id, n, runner->Run(runner->Case("radau", id, "", n)));
      rows.push_back(row);
      if (row["ok"].get<bool>() && row["J_error"].get<double>() <= kRadauTarget &&
          row["J_simulated_error"].get<double>() <= kRadauTarget) {
        reached = row;
        break;
      }
    }
    Json s;
    s["problem"] = CatalogueId(id);
    s["reached"] = !reached.is_null();
    if (!reached.is_null()) s["radau"] = reached;
    Json dmoc, hermite;
    for (const Json& r : baselines.value("rows", Json::array())) {
      if (r.value("problem", "") != CatalogueId(id)) continue;
      if (r.value("dmoc_settings", "").rfind("for J to 1e-6", 0) == 0) {
        dmoc = {{"settings", r["dmoc_settings"]}, {"J_error", r["dmoc_J_error"]},
                {"seconds", r["dmoc_seconds"]}, {"cpu_seconds", r.value("dmoc_cpu_seconds", Json())},
                {"iterations", r["dmoc_iterations"]}, {"ok", r["dmoc_ok"]}};
        hermite = {{"intervals", r["intervals"]}, {"J_error", r["baseline_J_error"]},
                   {"J_simulated_error", r["baseline_J_simulated_error"]},
                   {"seconds", r["baseline_seconds"]}, {"iterations", r["baseline_iterations"]}};
      }
    }
    if (dmoc.is_null()) {
      const CaseOptions fast_case = JAccuracyCase(id, *runner);
      const Json fast = AccuracyRow(id, runner->Run(fast_case), Json::object());
      const double j_star = ocp::CatalogueReferenceCost(CatalogueId(id));
      dmoc = {{"settings", JAccuracyLabel(fast_case)},
              {"J_error", std::abs(Number(fast, "J") - j_star) / j_star},
              {"seconds", fast["solve_seconds"]}, {"cpu_seconds", fast["solve_cpu_seconds"]},
              {"iterations", fast.value("iterations", 0)}, {"ok", fast["ok"]}};
    }
    s["dmoc"] = dmoc;
    if (!hermite.is_null()) s["hermite_simpson"] = hermite;
    if (!reached.is_null()) {
      s["dmoc_over_radau"] = Number(dmoc, "seconds") / Number(reached, "seconds");
      s["dmoc_cpu_over_radau_cpu"] = Number(dmoc, "cpu_seconds") / Number(reached, "cpu_seconds");
    }
    summary.push_back(s);
  }
  return {{"available", true}, {"target", kRadauTarget}, {"rows", rows}, {"summary", summary}};
}

// The numbers of one scaling measurement (a gradient case).
Json ScalingPoint(const Json& g) {
  Json p;
  p["ok"] = g.value("ok", false);
  if (g.contains("error")) p["error"] = g["error"];
  if (g.contains("size")) p["size"] = g["size"];
  p["overrides"] = g.value("overrides", Json::array());
  p["gradient_seconds"] = MedianOf(g, "gradient_seconds");
  p["gradient_cpu_seconds"] =
      g.contains("gradient_seconds") ? Number(g["gradient_seconds"], "cpu_median") : kNan;
  p["gradient_seconds_all"] = g.contains("gradient_seconds") ? g["gradient_seconds"]["all"] : Json();
  p["forward_seconds"] = MedianOf(g, "forward_seconds");
  p["forward_cpu_seconds"] =
      g.contains("forward_seconds") ? Number(g["forward_seconds"], "cpu_median") : kNan;
  p["gradient_forward_part_seconds"] = Number(g, "gradient_forward_part_seconds");
  p["gradient_backward_part_seconds"] = Number(g, "gradient_backward_part_seconds");
  p["forward_steps"] = Number(g, "forward_steps");
  p["J0_spread"] = Number(g, "J0_spread");
  p["gradient_spread"] = Number(g, "gradient_spread");
  p["gradient_norm_inf"] = Number(g, "gradient_norm_inf");
  p["peak_rss_mb"] = PeakMb(g);
  return p;
}

Json ScalingSection(const DriverOptions& o, Runner* runner) {
  Json points = Json::array();
  std::vector<double> links, gradient, gradient_cpu, forward;
  double ch64_mb = kNan;
  std::string ch64_source = "not run";
  for (int n : o.quick ? kQuickChainLinks : kChainLinks) {
    const std::string id = "ch-" + std::to_string(n);
    if (!Selected(o, id)) continue;
    Json p = ScalingPoint(runner->Run(runner->Case("gradient", id, "", kScalingIntervals)));
    p["links"] = n;
    // A failed point is measured again with the settings of kFallbacks, in turn until one
    // works; shown beside it and kept out of the slope: the failure is the result, the second
    // row says what the size costs.
    if (!p["ok"].get<bool>()) {
      for (const std::string& fallback : kFallbacks) {
        CaseOptions c = runner->Case("gradient", id, "", kScalingIntervals);
        c.overrides.push_back(fallback);
        Json f = ScalingPoint(runner->Run(c));
        f["links"] = n;
        p["fallbacks"].push_back(f);
        if (f["ok"].get<bool>()) break;
      }
    }
    points.push_back(p);
    if (p["ok"].get<bool>()) {
      links.push_back(n);
      gradient.push_back(p["gradient_seconds"].get<double>());
      gradient_cpu.push_back(p["gradient_cpu_seconds"].get<double>());
      forward.push_back(p["forward_seconds"].get<double>());
    }
    if (n == 64) {
      if (p["ok"].get<bool>()) {
        ch64_mb = p["peak_rss_mb"].get<double>();
        ch64_source = "the file's settings";
      } else {
        ch64_source = "failed";
        for (const Json& f : p.value("fallbacks", Json::array())) {
          if (f["ok"].get<bool>()) {
            ch64_mb = f["peak_rss_mb"].get<double>();
            ch64_source = f["overrides"][0].get<std::string>();
          }
        }
      }
    }
  }
  return {{"intervals", kScalingIntervals},
          {"points", points},
          {"gradient_slope", LogLogSlope(links, gradient)},
          {"gradient_cpu_slope", LogLogSlope(links, gradient_cpu)},
          {"forward_slope", LogLogSlope(links, forward)},
          {"ch64_peak_rss_mb", ch64_mb},
          {"ch64_peak_rss_from", ch64_source},
          {"target_ch64_peak_rss_mb", kTargetChainMemoryMb},
          {"target_gradient_slope", kTargetGradientSlope}};
}

// Reads J of every job row DIR/jobs/<id>.json (batch_command.cc's layout).
std::map<int, double> BatchCosts(const std::string& dir, int* failed,
                                 std::vector<double>* job_seconds) {
  std::map<int, double> costs;
  *failed = 0;
  job_seconds->clear();
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir + "/jobs", ec)) {
    if (entry.path().extension() != ".json") continue;
    std::ifstream in(entry.path());
    Json row;
    try {
      in >> row;
    } catch (...) {
      ++*failed;
      continue;
    }
    const int id = row.value("job", 0);
    if (row.contains("wall_seconds") && row["wall_seconds"].is_number())
      job_seconds->push_back(row["wall_seconds"].get<double>());
    // "not_converged" rows carry a J too: the comparison is about the two runs agreeing.
    if (!row.contains("J") || !row["J"].is_number()) {
      ++*failed;
      continue;
    }
    costs[id] = row["J"].get<double>();
  }
  return costs;
}

Json BatchSection(const DriverOptions& o, Runner* runner) {
  Json b;
  b["target_ratio"] = kTargetBatchRatio;
  if (o.dmoc_path.empty() || !fs::exists(o.dmoc_path)) {
    b["available"] = false;
    b["reason"] = "no dmoc executable at '" + o.dmoc_path + "'";
    return b;
  }
  const ChildResult help = runner->RunCommand({o.dmoc_path, "batch", "--help"}, "batch-help");
  if (!help.ok()) {
    b["available"] = false;
    b["reason"] = "this dmoc has no `batch` command";
    return b;
  }
  b["available"] = true;
  // The catalogue problems as shipped (their own solver settings), one job each.
  // CH-4 is left out: one 20 s job would bound the --jobs 2 time by itself.
  std::vector<std::string> ids = {"sm-1a", "sm-1b", "sm-1c", "pd-2a", "pd-2b", "mp-3a", "mp-3b",
                                  "ch-2"};
  const std::string manifest = runner->work_dir() + "/manifest.txt";
  {
    std::ofstream out(manifest);
    out << "# dmoc_bench: catalogue jobs for the batch speed-up\n";
    for (const std::string& id : ids) out << o.source_dir << "/problems/" << id << ".yaml\n";
  }
  b["jobs"] = ids;
  Json runs = Json::array();
  std::map<int, std::map<int, double>> costs;
  for (int jobs : {1, 2}) {
    const std::string out = runner->work_dir() + "/batch-" + std::to_string(jobs);
    const auto load = LoadAverage();
    std::fprintf(stderr, "[batch] --jobs %d ... ", jobs);
    const ChildResult r = runner->RunCommand(
        {o.dmoc_path, "batch", manifest, "--jobs", std::to_string(jobs), "--out", out},
        "batch-" + std::to_string(jobs));
    // dmoc batch exits 1 when some job did not converge; the run still counts when it ended
    // by itself and every job has its row.
    const bool finished = r.started && r.exited && !r.timed_out;
    std::fprintf(stderr, "%s (exit %d) %.2f s\n", finished ? "done" : "FAILED", r.exit_code,
                 r.wall_seconds);
    int failed = 0;
    std::vector<double> job_seconds;
    costs[jobs] = BatchCosts(out, &failed, &job_seconds);
    double sum = 0.0, longest = 0.0;
    for (double t : job_seconds) {
      sum += t;
      longest = std::max(longest, t);
    }
    const double cpu = r.user_seconds + r.system_seconds;
    Json run = {{"jobs", jobs},
                {"exit_code", r.exit_code},
                {"cores_used", r.wall_seconds > 0.0 ? cpu / r.wall_seconds : kNan},
                {"load_average_1min_before", load[0]},
                {"sum_job_seconds", sum},
                {"longest_job_seconds", longest},
                {"ok", finished && static_cast<int>(costs[jobs].size()) + failed ==
                                       static_cast<int>(ids.size())},
                {"wall_seconds", r.wall_seconds},
                {"cpu_seconds", cpu},
                {"peak_rss_mb", r.max_rss_mb},
                {"finished_jobs", costs[jobs].size()},
                {"failed_jobs", failed}};
    if (!run["ok"].get<bool>()) run["error"] = FileTail(runner->work_dir() + "/batch-" + std::to_string(jobs) + ".log", 600);
    runs.push_back(run);
  }
  b["runs"] = runs;
  b["ratio"] = runs[1]["wall_seconds"].get<double>() / runs[0]["wall_seconds"].get<double>();
  // The best two threads can do with these jobs: the longest job, or half of all of them.
  const double sum1 = runs[0]["sum_job_seconds"].get<double>();
  b["ideal_ratio"] =
      sum1 > 0.0 ? std::max(runs[0]["longest_job_seconds"].get<double>(), 0.5 * sum1) / sum1 : kNan;
  double max_diff = 0.0;
  int compared = 0;
  for (const auto& [id, j1] : costs[1]) {
    const auto it = costs[2].find(id);
    if (it == costs[2].end()) continue;
    max_diff = std::max(max_diff, std::abs(it->second - j1) / std::max(1.0, std::abs(j1)));
    ++compared;
  }
  b["jobs_compared"] = compared;
  b["max_J_difference"] = compared > 0 ? max_diff : kNan;  // relative, floor 1
  b["J_agrees"] = compared == static_cast<int>(ids.size()) && max_diff <= 1e-12;
  return b;
}

}  // namespace

nlohmann::json RunBenchmarks(const DriverOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  Json results;
  results["schema"] = "dmoc-bench/1";
  Json meta = MachineInfo(o.source_dir);
  const auto load = LoadAverage();
  meta["load_average_start"] = {load[0], load[1], load[2]};
  meta["mode"] = o.quick ? "quick" : "full";
  meta["repetitions"] = o.quick ? 1 : o.repetitions;
  meta["warmup"] = o.quick ? 0 : 1;
  meta["budget_seconds"] = o.budget_seconds;
  meta["solve_time_limit_seconds"] = o.solve_time_limit_seconds;
  meta["timer"] = "wall clock (steady_clock), median of the repetitions";
  meta["memory"] = "peak resident set (ru_maxrss) of the child process running the case";
  Runner runner(o);
  Json accuracy = o.accuracy ? AccuracySection(o, &runner) : Json::object();
  results["accuracy"] = accuracy.value("rows", Json::array());
  results["references"] = accuracy.value("references", Json::array());
  if (o.baselines) results["baselines"] = BaselineSection(o, &runner, accuracy);
  if (o.radau) results["radau_baseline"] = RadauSection(o, &runner, results.value("baselines", Json::object()));
  if (o.scaling) results["scaling"] = ScalingSection(o, &runner);
  if (o.batch) results["batch"] = BatchSection(o, &runner);
  const auto load_end = LoadAverage();
  meta["load_average_end"] = {load_end[0], load_end[1], load_end[2]};
  meta["total_seconds"] =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  results["meta"] = meta;
  return results;
}

}  // namespace bench
