#include "apps/run_outputs.h"

#include <cmath>

#include "apps/option_tables.h"
#include "apps/outputs.h"
#include "apps/plot.h"
#include "apps/plot_constraints.h"
#include "ocp/problem/control_parameterization.h"

namespace apps {
namespace {
nlohmann::json Number(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(); }
}  // namespace

nlohmann::json MakeSummary(const LoadedProblem& p, const SimulationResult& sim,
                           const RunInfo& info) {
  const dae::IntegratorOptions& io = p.spec.solver.options.integrator;
  const dae::IntegratorStats& st = sim.trajectory.stats;
  nlohmann::json j;
  j["problem"] = p.spec.name;
  j["file"] = p.spec.file;
  j["overrides"] = p.overrides;
  j["command"] = info.command;
  j["J"] = Number(sim.cost);
  j["J_running"] = Number(sim.running_cost);
  j["J_terminal"] = Number(sim.terminal_cost);
  j["converged"] = info.converged;
  j["stop_reason"] = info.stop_reason;
  j["message"] = info.message;
  j["iterations"] = info.iterations;
  j["forward_solves"] = info.forward_solves;
  j["backward_solves"] = info.backward_solves;
  j["gradient_norm"] = Number(info.gradient_norm);
  j["relative_gradient_norm"] = Number(info.relative_gradient_norm);
  j["wall_seconds"] = info.wall_seconds;
  j["max_constraint_violation"] = Number(sim.max_constraint_violation);
  const double tf = std::isfinite(info.tf) ? info.tf : p.spec.tf;
  j["control"] = {{"parameterization", ocp::ControlKindName(p.spec.control.kind)},
                  {"intervals", p.spec.control.intervals},
                  {"t0", p.spec.t0},
                  {"tf", tf}};
  if (p.spec.free_final_time) j["tf"] = Number(tf);
  if (!p.spec.variables.empty()) {
    j["variables"] = nlohmann::json::object();
    for (const auto& [name, value] : info.variables) j["variables"][name] = Number(value);
  }
  if (std::isfinite(info.free_time_residual)) {
    j["free_final_time"] = {{"H_tf", Number(info.hamiltonian_tf)},
                            {"residual", Number(info.free_time_residual)},
                            {"relative_residual", Number(info.free_time_relative)},
                            {"relative_H_spread", Number(info.hamiltonian_relative_spread)}};
  }
  if (p.spec.final_time_weight > 0.0) j["J_final_time"] = Number(p.spec.final_time_weight * (tf - p.spec.t0));
  if (info.coefficients.size()) {
    j["control"]["coefficients"] =
        std::vector<double>(info.coefficients.data(),
                            info.coefficients.data() + info.coefficients.size());
  }
  // The options as the field tables name them (option_tables.h), the run's statistics beside.
  j["integrator"] = EchoFields(IntegratorFields(), io);
  j["integrator"]["steps"] = st.steps;
  j["integrator"]["residual_evals"] = st.residual_evals;
  j["integrator"]["jacobian_evals"] = st.jacobian_evals;
  if (info.command == "solve") {
    const ocp::SolverOptions& so = p.spec.solver.options;
    j["solver"] = EchoFields<ocp::MinimizerOptions>(MinimizerFields(), so);  // time_limit null: none
    j["solver"].update(EchoFields<ocp::ContinuationOptions>(ContinuationFields(), so));
    j["solver"].update(EchoFields<ocp::TranscriptionOptions>(TranscriptionFields(), so));
    j["solver"].update(EchoFields(CollocationFields(), so.collocation));
    j["solver"]["threads"] = info.threads;
  }
  if (!info.constraints.empty()) {
    nlohmann::json list = nlohmann::json::array();
    for (const ocp::ConstraintReport& c : info.constraints)
      list.push_back({{"name", c.name}, {"kind", c.kind}, {"value", Number(c.value)},
                      {"lower", Number(c.lower)}, {"upper", Number(c.upper)},
                      {"multiplier", Number(c.multiplier)}, {"active", c.active}});
    for (size_t k = 0; k < info.constraints.size(); ++k)
      if (info.constraints[k].kind == "path")
        list[k]["grid_points"] = info.constraints[k].grid_points;
    j["constraints"] = list;
  }
  if (info.collocation.used) {
    const ocp::collocation::CollocationReport& r = info.collocation;
    nlohmann::json passes = nlohmann::json::array();
    for (const auto& pass : r.passes)
      passes.push_back({{"intervals", pass.intervals}, {"iterations", pass.iterations},
                        {"nlp_cost", Number(pass.nlp_cost)},
                        {"resimulated_cost", Number(pass.resimulated_cost)},
                        {"estimated_error", Number(pass.estimated_error)},
                        {"status", pass.status},
                        {"seconds", pass.seconds}});
    // J above is the re-simulated one (IDAS on the returned control); the NLP's beside it.
    j["collocation"] = {{"nlp_cost", Number(r.nlp_cost)},
                        {"resimulated_cost", Number(sim.cost)},
                        {"relative_difference", Number((r.nlp_cost - sim.cost) /
                                                       std::max(1.0, std::abs(sim.cost)))},
                        {"status", r.status},
                        {"start", r.start},
                        {"mesh_intervals", r.mesh_intervals},
                        {"variables", r.variables},
                        {"constraints", r.constraints},
                        {"jacobian_nonzeros", r.jacobian_nonzeros},
                        {"hessian_nonzeros", r.hessian_nonzeros},
                        {"mesh_passes", passes},
                        {"subintervals", r.subintervals},
                        {"refinement", r.refined ? nlohmann::json(r.refinement_met ? "met" : "not met")
                                                 : nlohmann::json("off")},
                        {"ipopt_seconds", r.ipopt_seconds},
                        {"ipopt_cpu_seconds", r.ipopt_cpu_seconds},
                        {"setup_seconds", r.setup_seconds},
                        {"costate_relative_difference", Number(r.costate_difference)}};
  }
  j["multiplier_convention"] = kMultiplierConvention;
  std::vector<std::string> columns = TrajectoryColumns(*p.model);
  std::vector<std::string> units;  // one per column: what compare --plot labels its axes with
  for (const ColumnKind& kind : TrajectoryColumnKinds(*p.model)) units.push_back(kind.unit);
  for (const char* kind : {"terminal", "path"})  // ConstraintColumns' order
    for (const ConstraintSpec& c : p.spec.constraints) {
      if (c.kind != kind) continue;
      columns.push_back("constraint." + c.name);
      units.push_back(ConstraintUnit(p.spec, c));
    }
  j["columns"] = columns;
  j["column_units"] = units;
  return j;
}

std::vector<std::string> WriteRunOutputs(const std::string& dir, const LoadedProblem& p,
                                         const SimulationResult& sim, const RunInfo& info,
                                         const FigureOptions& figures) {
  MakeDirectories(dir);
  std::vector<std::string> written;
  const ExtraColumns constraint_columns = ConstraintColumns(
      info.solved_problem ? *info.solved_problem : p.problem, sim.trajectory);
  WriteFileAtomically(dir + "/trajectory.csv",
                      TrajectoryCsv(*p.model, sim.trajectory, constraint_columns));
  written.push_back(dir + "/trajectory.csv");
  WriteFileAtomically(dir + "/summary.json", MakeSummary(p, sim, info).dump(2) + "\n");
  written.push_back(dir + "/summary.json");
  if (figures.enabled) {
    for (const std::string& f :
         WriteTrajectoryPlots(dir, *p.model, sim.trajectory, p.spec.name, figures)) {
      written.push_back(f);
    }
    if (figures.columns.empty()) {
      const std::string f = WriteConstraintPlot(dir, p.spec, sim.trajectory.t, constraint_columns,
                                                p.spec.name, figures.format);
      if (!f.empty()) written.push_back(f);
    }
  }
  return written;
}

ExtraColumns ConstraintColumns(const ocp::Problem& problem, const dae::Trajectory& trajectory) {
  ExtraColumns out;  // the terminal constraints, then the path constraints (integrals: none)
  const size_t nt = trajectory.t.size();
  for (const ocp::TerminalConstraint& c : problem.terminal_constraints) {
    std::vector<double> values;
    for (size_t k = 0; k < nt; ++k) {
      const Eigen::Index col = static_cast<Eigen::Index>(k);
      values.push_back(c.g(trajectory.q.col(col), trajectory.v.col(col), nullptr, nullptr));
    }
    out.emplace_back("constraint." + c.name, values);
  }
  for (const ocp::PathConstraint& c : problem.path_constraints) {
    std::vector<double> values;
    for (size_t k = 0; k < nt; ++k) {
      const Eigen::Index col = static_cast<Eigen::Index>(k);
      values.push_back(c.g(trajectory.t[k], trajectory.q.col(col), trajectory.v.col(col),
                           trajectory.lambda.col(col), trajectory.u.col(col), nullptr, nullptr,
                           nullptr, nullptr));
    }
    out.emplace_back("constraint." + c.name, values);
  }
  return out;
}

std::string OutputDirectory(const std::string& out, const LoadedProblem& p,
                            const std::string& suffix) {
  return out.empty() ? "out/" + p.spec.name + suffix : out;
}

}  // namespace apps
