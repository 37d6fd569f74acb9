// path_aggregate [RESULTS.md [LABEL ...]]: MP-3c (problems/mp-3c.yaml) with its shoulder-force
// path constraint imposed per grid point (the active set, docs/constrained-control.md §6.3) and
// as KS aggregates over a ladder of rho and windows K (PROBLEM_FORMAT.md, `aggregate: ks`), one
// solve each, one after the other in this run: the J reached and its error against the
// committed collocation reference, the largest shoulder force on a re-simulated grid of 2001
// points, IPOPT's iterations, forward and backward solves, CPU and wall time, and the load
// average before each solve (the machine is shared: compare CPU times within the run). With
// labels only those rows (for trials; the committed table is the full ladder). Not a test.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "apps/loaded_problem.h"
#include "common/input_error.h"
#include "ocp/adjoint/augmented_system.h"
#include "ocp/objective/ocp_objective.h"
#include "ocp/solve.h"
#include "problems/reference/constrained_references.h"

namespace {

struct Variant {
  std::string label;
  std::vector<std::string> sets;
};

struct Row {
  std::string label, stop;
  double J = NAN, force = NAN, force_t = NAN, multiplier = NAN, cpu = NAN, wall = NAN;
  int iterations = 0, forward = 0, backward = 0;
  std::string load, note;
};

std::string LoadAverage() {
  std::ifstream in("/proc/loadavg");
  std::string one, five, fifteen;
  in >> one >> five >> fifteen;
  return one + " " + five + " " + fifteen;
}

std::vector<Variant> Ladder() {
  std::vector<Variant> v = {{"active set (per point)", {}}};
  auto ks = [](const std::string& rho, int windows) {
    std::vector<std::string> sets = {"constraints.shoulder.aggregate=ks",
                                     "constraints.shoulder.rho=" + rho};
    if (windows > 1) sets.push_back("constraints.shoulder.windows=" + std::to_string(windows));
    return Variant{"KS rho " + rho + (windows > 1 ? ", K " + std::to_string(windows) : ""), sets};
  };
  for (const char* rho : {"1e3", "1e4", "1e5", "1e2"}) v.push_back(ks(rho, 1));
  for (int k : {16, 4}) v.push_back(ks("1e4", k));
  v.push_back(ks("1e5", 16));
  return v;
}

// The largest path function value on 2001 re-simulated points, lambda from the augmented system.
void FineForce(const apps::LoadedProblem& lp, const Eigen::VectorXd& c, Row* r) {
  std::vector<double> fine(2001);
  for (size_t i = 0; i < fine.size(); ++i)
    fine[i] = lp.problem.t0 + (lp.problem.tf - lp.problem.t0) * i / 2000.0;
  ocp::OcpObjective objective(lp.problem, lp.spec.solver.options.integrator);
  dae::Trajectory tr;
  double cost = 0.0;
  std::string error;
  if (!objective.Simulate(c, fine, &tr, &cost, nullptr, nullptr, &error)) {
    r->note = "re-simulation: " + error;
    return;
  }
  ocp::AugmentedSystem aug(*lp.problem.model);
  const ocp::PathConstraint& path = lp.problem.path_constraints[0];
  r->force = -INFINITY;
  for (size_t i = 0; i < fine.size(); ++i) {
    const Eigen::Index k = static_cast<Eigen::Index>(i);
    Eigen::VectorXd lambda;
    aug.Solve(tr.q.col(k), tr.v.col(k), tr.u.col(k), &lambda, nullptr);
    const double g = path.g(tr.t[i], tr.q.col(k), tr.v.col(k), lambda, tr.u.col(k), nullptr,
                            nullptr, nullptr, nullptr);
    if (g > r->force) {
      r->force = g;
      r->force_t = tr.t[i];
    }
  }
}

Row Run(const std::string& file, const Variant& v) {
  Row r;
  r.label = v.label;
  r.load = LoadAverage();
  std::vector<std::string> sets = v.sets;
  sets.push_back("solver.time_limit=1200");
  const std::clock_t cpu0 = std::clock();
  const auto wall0 = std::chrono::steady_clock::now();
  try {
    const apps::LoadedProblem lp = apps::LoadProblem(file, sets);
    ocp::SolverSummary s;
    ocp::Solution sol;
    ocp::Solve(lp.spec.solver.options, lp.problem, apps::OutputTimes(lp), Eigen::VectorXd(), &s,
               &sol);
    r.cpu = double(std::clock() - cpu0) / CLOCKS_PER_SEC;
    r.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    r.stop = ocp::TerminationTypeName(s.termination_type);
    r.iterations = s.num_iterations;
    r.forward = s.forward_solves;
    r.backward = s.backward_solves;
    if (!sol.ok) {
      r.note = sol.message;
      return r;
    }
    r.J = sol.cost;
    for (const ocp::ConstraintReport& c : s.constraints)
      if (c.kind == "path") r.multiplier = c.multiplier;
    FineForce(lp, sol.coefficients, &r);
  } catch (const common::InputError& e) {
    r.stop = "refused";
    r.note = e.what();
  }
  return r;
}

std::string Num(double x, const char* f = "{:.10g}") {
  return std::isfinite(x) ? fmt::format(fmt::runtime(f), x) : "-";
}

}  // namespace

int main(int argc, char** argv) {
  const std::string results =
      argc > 1 ? argv[1] : std::string(DMOC_SOURCE_DIR) + "/bench/results/path-aggregate.md";
  const std::string file = std::string(DMOC_SOURCE_DIR) + "/problems/mp-3c.yaml";
  const problems::ConstrainedReference* ref = problems::FindConstrainedReference("MP-3c");
  const double f_max = 24.0;
  std::vector<Variant> variants;
  for (const Variant& v : Ladder()) {
    bool wanted = argc <= 2;
    for (int a = 2; a < argc; ++a) wanted = wanted || v.label == argv[a];
    if (wanted) variants.push_back(v);
  }
  std::string md =
      "# MP-3c: the path constraint per grid point (active set) against KS aggregates\n\n"
      "`build/bench/constrained/path_aggregate` (bench/constrained/path_aggregate.cc); "
      "problems/mp-3c.yaml (grid 240, IPOPT, rtol 1e-9) with the shoulder constraint as set "
      "in the first column, one solve each, one after the other in this run. `err J`: (J - "
      "J_ref) / J_ref against the collocation reference J_ref = " +
      Num(ref ? ref->J : NAN) +
      " (problems/reference/constrained_references.h). `force`: the largest shoulder force "
      "on 2001 re-simulated points, `over`: (force - F_max) / F_max (negative: inside). "
      "`mult`: the path constraint's multiplier (sum over its rows; reference " +
      Num(ref ? ref->path_multiplier_integral : NAN, "{:.6g}") +
      "). CPU: the process's CPU time of the solve (with the re-simulation); load: "
      "/proc/loadavg before it (2 cores).\n\n"
      "| shoulder constraint | stop | J | err J | force N | over | mult | iterations | forward "
      "| backward | CPU s | wall s | load |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const Variant& v : variants) {
    std::fprintf(stderr, "%s ...\n", v.label.c_str());
    const Row r = Run(file, v);
    const double err = ref ? (r.J - ref->J) / ref->J : NAN;
    const std::string line = fmt::format(
        "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |\n", r.label,
        r.stop.empty() ? "-" : r.stop, Num(r.J), Num(err, "{:.1e}"), Num(r.force, "{:.7f}"),
        Num((r.force - f_max) / f_max, "{:.1e}"), Num(r.multiplier, "{:.6g}"), r.iterations,
        r.forward, r.backward, Num(r.cpu, "{:.1f}"), Num(r.wall, "{:.1f}"), r.load);
    md += line;
    if (!r.note.empty()) md += "|  | " + r.note + " |\n";
    std::fputs(line.c_str(), stderr);
    std::ofstream(results) << md;  // after every row: a long ladder keeps what it measured
  }
  std::ofstream(results) << md;
  std::fputs(md.c_str(), stdout);
  return 0;
}
