#include "bench/harness/bench_cases.h"

#include <time.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "apps/loaded_problem.h"
#include "apps/option_tables.h"
#include "apps/outputs.h"
#include "apps/solve_core.h"
#include "bench/harness/statistics.h"
#include "common/input_error.h"
#include "testing/catalogue_problems.h"
#include "ocp/objective/ocp_objective.h"
#include "ocp/solve.h"
#include "ocp/solver_summary.h"
#include "problems/reference/reference_problem.h"
#include "problems/reference/solve_reference.h"

#ifdef DMOC_BENCH_HAVE_RADAU
#include "bench/baselines/radau_baseline.h"
#endif
#ifdef DMOC_BENCH_HAVE_BASELINE
#include "bench/baselines/collocation.h"
#endif

namespace bench {
namespace {

using Json = nlohmann::json;

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

double ProcessCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

// Wall and process CPU time of one run. The CPU time is what the run cost this process alone;
// the wall time grows with whatever else runs on the cores (the load average says how much).
struct Sample {
  double wall = 0.0, cpu = 0.0;
};

Sample TimeOnce(const std::function<void()>& run) {
  const double cpu = ProcessCpuSeconds();
  const auto start = std::chrono::steady_clock::now();
  run();
  return {SecondsSince(start), ProcessCpuSeconds() - cpu};
}

// Warm-up, then the timed repetitions; fewer when the warm-up says they would not fit the
// budget (at least one). With no warm-up the first timed run decides. A warm-up longer than
// half the budget is itself a measurement (what a warm-up removes, page faults and cold
// caches, is milliseconds against such a run): warmup_counted says so.
struct Timings {
  std::vector<double> seconds, cpu_seconds;
  double median = 0.0, cpu_median = 0.0;
  bool warmup_counted = false;
  void Add(const Sample& s) {
    seconds.push_back(s.wall);
    cpu_seconds.push_back(s.cpu);
  }
  Json ToJson() const {
    return {{"median", median},          {"all", seconds},
            {"cpu_median", cpu_median},  {"cpu_all", cpu_seconds},
            {"warmup_counted", warmup_counted}};
  }
};

Timings TimeRepeated(const CaseOptions& o, const std::function<void()>& run) {
  Sample probe;
  for (int i = 0; i < o.warmup; ++i) probe = TimeOnce(run);
  Timings t;
  int repetitions = std::max(1, o.repetitions);
  if (o.warmup == 0) {
    probe = TimeOnce(run);
    t.Add(probe);
  } else if (probe.wall > 0.5 * o.budget_seconds) {
    t.Add(probe);
    t.warmup_counted = true;
  }
  if (probe.wall > 0.0 && probe.wall * repetitions > o.budget_seconds) {
    repetitions = std::max(1, static_cast<int>(o.budget_seconds / probe.wall));
  }
  while (static_cast<int>(t.seconds.size()) < repetitions) t.Add(TimeOnce(run));
  t.median = Median(t.seconds);
  t.cpu_median = Median(t.cpu_seconds);
  return t;
}

Json Rows(const Eigen::MatrixXd& m) {
  Json rows = Json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    std::vector<double> row(m.cols());
    for (Eigen::Index j = 0; j < m.cols(); ++j) row[j] = m(i, j);
    rows.push_back(row);
  }
  return rows;
}

// VmHWM of this process in MiB (the child's own view of its peak; the parent's ru_maxrss is
// the number reported).
double VmHwmMb() {
  std::ifstream in("/proc/self/status");
  std::string key;
  while (in >> key) {
    if (key == "VmHWM:") {
      double kb = 0.0;
      in >> kb;
      return kb / 1024.0;
    }
    std::getline(in, key);
  }
  return std::nan("");
}

apps::LoadedProblem Load(const CaseOptions& o, bool with_method) {
  std::vector<std::string> overrides;
  if (o.intervals > 0) overrides.push_back("control.intervals=" + std::to_string(o.intervals));
  if (with_method && !o.method.empty()) overrides.push_back(apps::SolverOverride("method", o.method));
  if (with_method && o.time_limit_seconds > 0.0) {
    overrides.push_back(apps::SolverOverride("time_limit", std::to_string(o.time_limit_seconds)));
  }
  overrides.insert(overrides.end(), o.overrides.begin(), o.overrides.end());
  return apps::LoadProblem(ProblemFile(o), overrides);
}

// An integrator option of the problem as summary.json echoes it (apps/option_tables.h).
Json Integrator(const apps::LoadedProblem& p, const char* key) {
  return apps::EchoFields(apps::IntegratorFields(), p.spec.solver.options.integrator).at(key);
}

Json ProblemSize(const apps::LoadedProblem& p) {
  const ocp::ControlParameterization param = p.problem.MakeParameterization();
  return {{"nq", p.model->nq()},
          {"nlambda", p.model->nlambda()},
          {"nu", p.model->nu()},
          {"intervals", param.intervals()},
          {"control", ocp::ControlKindName(param.kind())},
          {"num_parameters", param.num_parameters()},
          {"rtol", Integrator(p, "rtol")},
          {"atol", Integrator(p, "atol")},
          {"formulation", Integrator(p, "formulation")}};
}

// One forward solve (J only) and one gradient evaluation of the objective at c0, as the
// optimiser calls them; with the split of the gradient's time into forward and backward.
Json ObjectiveTimings(const CaseOptions& o, const apps::LoadedProblem& p) {
  ocp::OcpObjective objective(p.problem, p.spec.solver.options.integrator);
  const Eigen::VectorXd c0 = p.problem.InitialCoefficients();
  double cost = 0.0;
  Eigen::VectorXd gradient;
  std::string error;
  bool ok = true;
  // Every evaluation at c0 must give the same J and gradient: the spreads say whether the
  // objective's reused integrator memories carry state from one evaluation to the next.
  double first_cost = std::nan(""), cost_spread = 0.0, gradient_spread = 0.0;
  Eigen::VectorXd first_gradient;
  auto record = [&](bool with_gradient) {
    if (std::isnan(first_cost)) first_cost = cost;
    cost_spread = std::max(cost_spread, std::abs(cost - first_cost));
    if (!with_gradient) return;
    if (first_gradient.size() == 0) first_gradient = gradient;
    if (first_gradient.size() == gradient.size())
      gradient_spread = std::max(gradient_spread, (gradient - first_gradient).lpNorm<Eigen::Infinity>());
  };
  const Timings forward = TimeRepeated(o, [&]() {
    const bool e = objective.Evaluate(c0, &cost, nullptr, &error);
    if (e) record(false);
    ok = e && ok;
  });
  const long steps_before = objective.forward_stats().steps;
  const double fwd_before = objective.forward_seconds(), bwd_before = objective.backward_seconds();
  const long evaluations_before = objective.counters().backward_solves;
  const Timings grad = TimeRepeated(o, [&]() {
    const bool e = objective.Evaluate(c0, &cost, &gradient, &error);
    if (e) record(true);
    ok = e && ok;
  });
  const double n = std::max(1L, objective.counters().backward_solves - evaluations_before);
  Json j;
  j["ok"] = ok;
  if (!ok) j["error"] = error;
  j["J0"] = cost;
  j["forward_seconds"] = forward.ToJson();
  j["gradient_seconds"] = grad.ToJson();
  // Mean split inside the gradient evaluations (OcpObjective's own clocks).
  j["gradient_forward_part_seconds"] = (objective.forward_seconds() - fwd_before) / n;
  j["gradient_backward_part_seconds"] = (objective.backward_seconds() - bwd_before) / n;
  j["forward_steps"] = (objective.forward_stats().steps - steps_before) / n;
  j["J0_spread"] = cost_spread;
  j["gradient_spread"] = gradient_spread;
  j["gradient_norm_inf"] = first_gradient.size() ? first_gradient.lpNorm<Eigen::Infinity>() : std::nan("");
  return j;
}

Json RunSolve(const CaseOptions& o) {
  const apps::LoadedProblem p = Load(o, true);
  Json j;
  j["size"] = ProblemSize(p);
  apps::SolveOutcome outcome;
  std::vector<double> costs;
  const Timings solve = TimeRepeated(o, [&]() {
    outcome = apps::SolveLoaded(p, false);
    costs.push_back(outcome.ok ? outcome.simulation.cost : std::nan(""));
  });
  j["ok"] = outcome.ok;
  if (!outcome.ok) j["error"] = outcome.error;
  const apps::RunInfo& info = outcome.info;
  j["method"] = o.method;
  j["J"] = outcome.ok ? Json(outcome.simulation.cost) : Json(nullptr);
  // Every run of the same solve must give the same J (deterministic); the spread says so.
  double spread = 0.0;
  for (double c : costs) spread = std::max(spread, std::abs(c - costs.front()));
  j["J_spread_over_runs"] = spread;
  j["converged"] = info.converged;
  j["termination"] = info.stop_reason;
  j["message"] = info.message;
  j["iterations"] = info.iterations;
  j["forward_solves"] = info.forward_solves;
  j["backward_solves"] = info.backward_solves;
  j["gradient_norm"] = info.gradient_norm;
  j["solve_seconds"] = solve.ToJson();
  if (info.collocation.used) {
    // The lifted transcription's own split of the last repetition (wall): IPOPT, the rest.
    const ocp::collocation::CollocationReport& r = info.collocation;
    Json passes = Json::array();
    for (const auto& pass : r.passes)
      passes.push_back({{"intervals", pass.intervals}, {"iterations", pass.iterations},
                        {"nlp_cost", pass.nlp_cost}, {"seconds", pass.seconds}});
    j["collocation"] = {{"nlp_cost", r.nlp_cost},           {"mesh_intervals", r.mesh_intervals},
                        {"variables", r.variables},         {"ipopt_seconds", r.ipopt_seconds},
                        {"setup_seconds", r.setup_seconds},
                        {"ipopt_cpu_seconds", r.ipopt_cpu_seconds}, {"passes", passes}};
  }
  if (outcome.ok) {
    const dae::Trajectory& tr = outcome.simulation.trajectory;
    j["t"] = tr.t;
    j["u"] = Rows(tr.u);
    j["max_constraint_violation"] = outcome.simulation.max_constraint_violation;
  }
  // ONE forward simulation, as `dmoc simulate` runs it on the file's initial guess.
  const std::unique_ptr<ocp::CostControl> guess = apps::InitialGuessControl(p);
  apps::SimulationResult sim;
  const Timings forward = TimeRepeated(o, [&]() { sim = apps::Simulate(p, *guess); });
  j["simulation_ok"] = sim.ok;
  j["simulation_seconds"] = forward.ToJson();
  j["objective"] = ObjectiveTimings(o, p);
  return j;
}

Json RunReference(const CaseOptions& o) {
  const apps::LoadedProblem p = Load(o, false);
  const problems::ReferenceProblem problem =
      problems::ReferenceProblem::Catalogue(CatalogueId(o.problem));
  problems::ReferenceOptions options;
  options.output_times = apps::OutputTimes(p);
  problems::ReferenceSolution solution;
  const Timings t = TimeRepeated(o, [&]() { solution = problems::SolveReference(problem, options); });
  Json j;
  j["ok"] = solution.status == problems::ReferenceStatus::kConverged;
  if (!j["ok"].get<bool>()) j["error"] = solution.message;
  j["J"] = solution.J;
  j["residual"] = solution.residual;
  j["newton_iterations"] = solution.newton_iterations;
  j["continuation_steps"] = solution.continuation_steps;
  j["seconds"] = t.ToJson();
  j["t"] = solution.t;
  j["u"] = Rows(solution.u);
  return j;
}

Json RunGradient(const CaseOptions& o) {
  const apps::LoadedProblem p = Load(o, false);
  Json j = ObjectiveTimings(o, p);
  j["size"] = ProblemSize(p);
  return j;
}

// The coefficients of a control written on the grid nodes (trajectory.csv): piecewise linear,
// the node values; piecewise constant, the value at each interval's left node (the right
// limit, which the CSV holds). The CSV prints the shortest exact decimal, so they are exact.
Eigen::VectorXd CoefficientsFromCsv(const std::string& csv, const std::vector<std::string>& inputs,
                                    const ocp::ControlParameterization& par) {
  const apps::CsvTable table = apps::ReadCsv(csv);
  const std::vector<double>& nodes = par.nodes();
  const int tcol = table.Column("t");
  const int bases = par.num_parameters() / par.nu();
  if (tcol < 0 || static_cast<int>(table.rows.size()) != static_cast<int>(nodes.size())) {
    throw common::InputError(csv, "expected a column t and one row per grid node (" +
                                   std::to_string(nodes.size()) + ")");
  }
  Eigen::VectorXd c(par.num_parameters());
  for (size_t i = 0; i < inputs.size(); ++i) {
    const int col = table.Column(inputs[i]);
    if (col < 0) throw common::InputError(csv, "no column '" + inputs[i] + "'");
    for (int k = 0; k < bases; ++k) {
      if (std::abs(table.rows[k][tcol] - nodes[k]) > 1e-12) {
        throw common::InputError(csv, "row " + std::to_string(k + 1) + " is not at node t = " +
                                       std::to_string(nodes[k]));
      }
      c[par.index(k, static_cast<int>(i))] = table.rows[k][col];
    }
  }
  return c;
}

Json RunCore(const CaseOptions& o) {
  const apps::LoadedProblem p = Load(o, false);
  const ocp::ControlParameterization file_par = p.problem.MakeParameterization();
  const ocp::Problem core =
      ocp::MakeCatalogueProblem(CatalogueId(o.problem), file_par.kind(), file_par.intervals());
  const ocp::SolverOptions& options = p.spec.solver.options;
  Json j;
  j["size"] = ProblemSize(p);
  bool ok = true;
  if (!o.controls.empty()) {
    const Eigen::VectorXd c =
        apps::IsJsonPath(o.controls)
            ? apps::CoefficientsFromSummary(p, o.controls)  // the core's parameterisation too
            : CoefficientsFromCsv(o.controls, p.spec.InputNames(), core.MakeParameterization());
    // The core's J at the point, and the file's problem through the same objective class: the
    // first against summary.json says file == code, the second that the objective and the
    // final solve of ocp::Solve agree.
    for (const auto& [key, problem] :
         {std::pair<const char*, const ocp::Problem*>{"J_core_at_controls", &core},
          {"J_file_at_controls", &p.problem}}) {
      ocp::OcpObjective objective(*problem, options.integrator);
      double cost = 0.0;
      std::string error;
      const bool e = objective.Evaluate(c, &cost, nullptr, &error);
      j[key] = e ? Json(cost) : Json(nullptr);
      if (!e) j[std::string(key) + "_error"] = error;
      ok = ok && e;
    }
  }
  if (o.core_solve) {
    const auto start = std::chrono::steady_clock::now();
    ocp::SolverSummary summary;
    ocp::Solution solution;
    ocp::Solve(options, core, apps::OutputTimes(p), p.problem.InitialCoefficients(), &summary,
               &solution);
    Json s;
    s["seconds"] = SecondsSince(start);
    s["termination"] = ocp::TerminationTypeName(summary.termination_type);
    s["message"] = summary.message;
    s["iterations"] = summary.num_iterations;
    s["forward_solves"] = summary.forward_solves + 1;
    s["backward_solves"] = summary.backward_solves + 1;
    s["relative_gradient_norm"] = summary.final_relative_gradient_norm;
    s["ok"] = summary.IsSolutionUsable() && solution.ok;
    s["J"] = s["ok"].get<bool>() ? Json(solution.cost) : Json(nullptr);
    if (!solution.ok) s["error"] = solution.message;
    j["solve"] = s;
    ok = ok && s["ok"].get<bool>();
  }
  j["ok"] = ok;
  return j;
}

Json RunBaseline(const CaseOptions& o) {
#ifdef DMOC_BENCH_HAVE_BASELINE
  const int n = o.intervals > 0 ? o.intervals : 100;
  const baselines::BaselineResult r =
      baselines::SolveCollocation(o.problem, n, std::max(1, o.repetitions));
  Json j;
  j["ok"] = r.converged;
  if (!r.converged) j["error"] = "IPOPT: " + r.status;
  j["intervals"] = n;
  j["J"] = r.J;
  j["J_reference"] = r.J_reference;
  // What the baseline's piecewise-constant control really costs (RK4 re-simulation).
  j["J_simulated"] = baselines::SimulatedCost(o.problem, r.u, n);
  j["ipopt_iterations"] = r.iterations;
  j["status"] = r.status;
  j["seconds"] = {{"median", r.seconds}, {"all", r.all_seconds}};
  j["cpu_seconds"] = r.cpu_seconds;
  return j;
#else
  return {{"ok", false}, {"error", "built without IPOPT (no collocation baseline)"}};
#endif
}

Json RunRadau(const CaseOptions& o) {
#ifdef DMOC_BENCH_HAVE_RADAU
  const int n = o.intervals > 0 ? o.intervals : 20;
  const baselines::RadauBaselineResult r =
      baselines::SolveRadauBaseline(o.problem, n, std::max(1, o.repetitions));
  Json j;
  j["ok"] = r.converged;
  if (!r.converged) j["error"] = "IPOPT: " + r.status;
  j["intervals"] = n;
  j["J"] = r.J;
  j["J_simulated"] = r.J_simulated;
  j["ipopt_iterations"] = r.iterations;
  j["status"] = r.status;
  j["seconds"] = {{"median", r.seconds}, {"all", r.all_seconds}};
  j["cpu_seconds"] = r.cpu_seconds;
  return j;
#else
  return {{"ok", false}, {"error", "built without IPOPT (no Radau baseline)"}};
#endif
}

}  // namespace

bool RadauAvailable() {
#ifdef DMOC_BENCH_HAVE_RADAU
  return true;
#else
  return false;
#endif
}

bool BaselineAvailable() {
#ifdef DMOC_BENCH_HAVE_BASELINE
  return true;
#else
  return false;
#endif
}

std::string ProblemFile(const CaseOptions& options) {
  return options.source_dir + "/problems/" + options.problem + ".yaml";
}

std::string CatalogueId(const std::string& file_id) {
  std::string id = file_id;
  for (size_t i = 0; i < id.size() && id[i] != '-'; ++i) {
    id[i] = static_cast<char>(std::toupper(static_cast<unsigned char>(id[i])));
  }
  return id;
}

nlohmann::json RunCase(const CaseOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  Json j;
  if (o.kind == "solve") {
    j = RunSolve(o);
  } else if (o.kind == "reference") {
    j = RunReference(o);
  } else if (o.kind == "gradient") {
    j = RunGradient(o);
  } else if (o.kind == "core") {
    j = RunCore(o);
  } else if (o.kind == "baseline") {
    j = RunBaseline(o);
  } else if (o.kind == "radau") {
    j = RunRadau(o);
  } else {
    throw common::InputError("--case", "unknown kind '" + o.kind +
                                        "' (solve, reference, gradient, core, baseline, radau)");
  }
  j["kind"] = o.kind;
  j["problem"] = o.problem;
  j["case_seconds"] = SecondsSince(start);
  j["vm_hwm_mb"] = VmHwmMb();
  return j;
}

}  // namespace bench
