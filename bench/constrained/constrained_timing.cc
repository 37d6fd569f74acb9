// constrained_timing [RESULTS.md]: every constrained catalogue problem whose file is shipped
// (problems/pd-2c.yaml, pd-2d, mp-3c, mp-3d) solved by `dmoc solve`'s code once per optimiser
// (solver.method ipopt and gradient_projection, and the file's own method when it is another),
// beside `dmoc reference`'s collocation solve of the same file, all in one run: wall time, the
// time over the reference's, iterations, forward and backward solves, J and its error against
// the committed reference value (problems/reference/constrained_references.h), tf and the
// variables, the largest constraint violation. One run of each (the solves take seconds to
// minutes); wall-clock on a shared machine, so compare the ratios within the run.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "apps/loaded_problem.h"
#include "apps/reference_core.h"
#include "apps/solve_core.h"
#include "common/input_error.h"
#include "ocp/minimizers/minimizer_options.h"
#include "problems/reference/constrained_references.h"

namespace {

struct Row {
  std::string method, stop, note;
  bool counts_solves = true;  // forward and backward solves apply (not to the reference)
  double seconds = NAN, J = NAN, tf = NAN, violation = NAN;
  int iterations = 0;
  long forward = 0, backward = 0;
  std::string variables;
};

Row Failed(const std::string& method, const std::string& stop, const std::string& note) {
  Row r;
  r.method = method;
  r.stop = stop;
  r.note = note;
  return r;
}

double Seconds(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// The largest violation of the file's constraints at the returned point.
double Violation(const std::vector<ocp::ConstraintReport>& constraints) {
  double v = 0.0;
  for (const ocp::ConstraintReport& c : constraints)
    v = std::max({v, c.lower - c.value, c.value - c.upper});
  return v;
}

std::string Variables(const apps::RunInfo& info) {
  std::string s;
  for (const auto& [name, value] : info.variables) s += fmt::format("{} = {:.8g} ", name, value);
  return s;
}

Row Fill(const std::string& method, double seconds, const apps::SimulationResult& sim,
         const apps::RunInfo& info) {
  Row r;
  r.method = method;
  r.seconds = seconds;
  r.stop = info.stop_reason;
  r.J = sim.cost;
  r.tf = info.tf;
  r.iterations = info.iterations;
  r.forward = info.forward_solves;
  r.backward = info.backward_solves;
  r.violation = Violation(info.constraints);
  r.variables = Variables(info);
  return r;
}

// method "collocation": solver.transcription collocation (the lifted transcription, IPOPT with
// exact derivatives; the method key does not apply to it).
Row Solve(const std::string& file, const std::string& method) {
  const auto start = std::chrono::steady_clock::now();
  try {
    const std::string set = method == "collocation" ? "solver.transcription=collocation"
                                                    : "solver.method=" + method;
    const apps::LoadedProblem p = apps::LoadProblem(file, {"solver.time_limit=120", set});
    const apps::SolveOutcome out = apps::SolveLoaded(p, false);
    if (!out.ok) return Failed(method, "failed", out.error);
    return Fill(method, Seconds(start), out.simulation, out.info);
  } catch (const common::InputError& e) {
    return Failed(method, "refused", e.what());
  }
}

Row Reference(const std::string& file) {
  const auto start = std::chrono::steady_clock::now();
  try {
    const apps::LoadedProblem p = apps::LoadProblem(file, {});
    const apps::ReferenceOutcome out = apps::SolveReferenceLoaded(p, false);
    if (!out.ok) return Failed("reference", "failed", out.error);
    Row r = Fill("reference (collocation)", Seconds(start), out.simulation, out.info);
    r.counts_solves = false;
    return r;
  } catch (const common::InputError& e) {
    return Failed("reference", "refused", e.what());
  }
}

std::string LoadAverage() {
  std::ifstream in("/proc/loadavg");
  std::string one, five, fifteen;
  in >> one >> five >> fifteen;
  return one + " " + five + " " + fifteen;
}

std::string Num(double x, const char* f = "{:.10g}") {
  return std::isfinite(x) ? fmt::format(fmt::runtime(f), x) : "-";
}

}  // namespace

int main(int argc, char** argv) {
  const std::string results =
      argc > 1 ? argv[1] : std::string(DMOC_SOURCE_DIR) + "/bench/results/constrained.md";
  std::string md = "# Constrained control: optimisers against the collocation reference\n\n"
                   "`build/bench/constrained/constrained_timing` (bench/constrained/); one run of "
                   "each solve, all in this run, one after the other. `t/ref`: the solve's wall "
                   "time over the reference's. `err J`: J - J_ref / |J_ref| against the committed "
                   "reference (problems/reference/constrained_references.h). `viol`: largest "
                   "violation of the file's constraints at the returned point (collocation: of the "
                   "re-simulated control). `collocation`: `solver.transcription: collocation` on "
                   "the file's control grid, one mesh interval per control interval. Iterations "
                   "of the reference and of collocation: IPOPT's (the reference: both meshes). "
                   "Load average at the start: " +
                   LoadAverage() + ".\n\n";
  for (const char* id : {"PD-2c", "PD-2d", "MP-3c", "MP-3d"}) {
    std::string lower = id;
    for (char& c : lower) c = static_cast<char>(std::tolower(c));
    const std::string file = std::string(DMOC_SOURCE_DIR) + "/problems/" + lower + ".yaml";
    if (!std::filesystem::exists(file)) continue;
    const problems::ConstrainedReference* committed = problems::FindConstrainedReference(id);
    std::vector<Row> rows = {Reference(file)};
    const std::string own = ocp::MethodName(apps::LoadProblem(file, {}).spec.solver.options.method);
    std::vector<std::string> methods = {"ipopt", "gradient_projection"};
    if (own != methods[0] && own != methods[1]) methods.push_back(own);
    methods.push_back("collocation");
    for (const std::string& method : methods) {
      std::fprintf(stderr, "%s %s\n", id, method.c_str());
      rows.push_back(Solve(file, method));
    }
    md += fmt::format("## {}\n\n| method | stop | s | t/ref | iterations | forward | backward | J "
                      "| err J | tf | variables | viol |\n|---|---|---|---|---|---|---|---|---|"
                      "---|---|---|\n", id);
    for (const Row& r : rows) {
      const double err = committed ? (r.J - committed->J) / std::abs(committed->J) : NAN;
      const bool ran = std::isfinite(r.seconds), solves = ran && r.counts_solves;
      md += fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |\n",
                        r.method, r.stop.empty() ? "-" : r.stop, Num(r.seconds, "{:.2f}"),
                        Num(r.seconds / rows[0].seconds, "{:.1f}"),
                        ran ? std::to_string(r.iterations) : "-",
                        solves ? std::to_string(r.forward) : "-",
                        solves ? std::to_string(r.backward) : "-", Num(r.J), Num(err, "{:.1e}"),
                        Num(r.tf),
                        r.variables.empty() ? "-" : r.variables, Num(r.violation, "{:.1e}"));
      if (!r.note.empty()) {
        std::string note = r.note;
        const size_t at = note.find(file);
        if (at != std::string::npos) note.replace(at, file.size(), "problems/" + lower + ".yaml");
        md += fmt::format("|  | {} |\n", note);
      }
    }
    md += "\n";
  }
  std::ofstream(results) << md;
  std::fputs(md.c_str(), stdout);
  return 0;
}
