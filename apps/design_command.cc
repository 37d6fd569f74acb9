// dmoc design FILE: solve a mechanism design problem (docs/mechanism-design.md) with the
// gradient projection or IPOPT and write summary.json and analyses.csv (the final design's
// analyses over the input grid).
#include <filesystem>
#include <fstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "apps/commands.h"
#include "apps/design_file.h"
#include "common/input_error.h"
#include "design/constrained_minimizer.h"
#include "design/design_nlp.h"

namespace apps {

namespace {

nlohmann::json SummaryJson(const design::DesignProblem& p, const design::MinimizerSummary& s,
                           const design::MechanismDesignNlp& nlp, const std::string& file) {
  nlohmann::json j;
  j["problem"] = p.id;
  j["file"] = file;
  j["method"] = s.method;
  j["converged"] = s.converged;
  j["stop_reason"] = s.stop_reason;
  j["cost"] = s.cost;
  j["cost_name"] = p.cost.name();
  for (int k = 0; k < s.b.size(); ++k) j["design"][p.variable_names[k]] = s.b[k];
  j["max_violation"] = s.max_violation;
  j["projected_gradient"] = s.projected_gradient;
  j["iterations"] = s.iterations;
  j["analyses"] = s.analyses;
  j["adjoint_solves"] = s.adjoint_solves;
  j["wall_seconds"] = s.wall_seconds;
  const auto& info = nlp.constraints();
  j["constraints"] = nlohmann::json::array();
  for (size_t i = 0; i < info.size(); ++i)
    j["constraints"].push_back({{"name", info[i].name},
                                {"equality", info[i].equality},
                                {"value", s.constraint_values[i]},
                                {"multiplier", s.multipliers.size() ? s.multipliers[i] : 0.0}});
  j["active"] = nlohmann::json::array();
  for (const auto& a : s.active)
    j["active"].push_back({{"name", a.name}, {"value", a.value}, {"multiplier", a.multiplier}});
  j["grid"] = {{"points", p.grid.alphas.size()},
               {"from", p.grid.alphas.front()},
               {"periodic", p.grid.periodic},
               {"quadrature", p.grid.periodic ? "periodic trapezoid" : "trapezoid"},
               {"range", p.grid.range()}};
  return j;
}

void WriteAnalyses(const std::string& path, const design::DesignProblem& p,
                   const design::DesignEvaluation& e) {
  std::ofstream out(path);
  const auto& m = e.data();
  std::vector<std::string> header{"alpha"};
  for (const auto& n : design::CoordinateNames(m)) header.push_back(n);
  for (const auto& b : m.bodies)
    for (const char* c : {".vx", ".vy", ".omega"}) header.push_back(b.name + c);
  for (const auto& b : m.bodies)
    for (const char* c : {".ax", ".ay", ".alpha"}) header.push_back(b.name + c);
  for (const auto& n : design::MultiplierNames(m)) header.push_back(n);
  for (const auto& pt : m.points)
    for (const char* c : {".x", ".y"}) header.push_back(pt.name + c);
  std::vector<Eigen::VectorXd> grid_values;
  for (const auto& c : p.constraints)
    if (c.functional.kind() == design::FunctionalKind::kGridPoint) {
      header.push_back(c.functional.name());
      grid_values.push_back(e.PointValues(c.functional));
    }
  for (size_t k = 0; k < header.size(); ++k) out << (k ? "," : "") << header[k];
  out << "\n";
  for (size_t j = 0; j < e.analysis().points.size(); ++j) {
    const design::GridState& s = e.analysis().points[j];
    out << fmt::format("{:.17g}", s.alpha);
    for (const Eigen::VectorXd* v : {&s.q, &s.v, &s.a, &s.lambda})
      for (int i = 0; i < v->size(); ++i) out << fmt::format(",{:.17g}", (*v)[i]);
    for (const auto& pt : m.points) {
      const auto pm = design::MovePoint<double>(pt.body, pt.s, s.q, s.v, s.a);
      out << fmt::format(",{:.17g},{:.17g}", pm.p.x(), pm.p.y());
    }
    for (const auto& g : grid_values) out << fmt::format(",{:.17g}", g[j]);
    out << "\n";
  }
}

}  // namespace

int RunDesign(const DesignRunOptions& options) {
  const design::DesignProblem p = ReadDesignFile(options.file, options.overrides);
  design::MinimizerOptions o;
  if (options.method == "ipopt") {
    if (!design::HaveIpopt())
      throw common::InputError("--method ipopt", "dmoc was built without IPOPT");
    o.method = design::MinimizerMethod::kIpopt;
  } else if (options.method != "gradient_projection") {
    throw common::InputError("--method " + options.method,
                             "expected gradient_projection or ipopt");
  }
  o.scale = p.scale;
  o.max_iterations = options.max_iterations;
  design::MechanismDesignNlp nlp(p);
  const design::MinimizerSummary s = design::Minimize(&nlp, o);
  if (s.b.size() != p.num_variables() ||
      (s.constraint_values.size() == 0 && !nlp.constraints().empty())) {
    fmt::print(stderr, "error: {}: {}\n", options.file, s.stop_reason);
    return kExitNumericalFailure;
  }
  const std::string dir = options.out.empty() ? "out/" + p.id : options.out;
  std::filesystem::create_directories(dir);
  const design::DesignEvaluation final_design(p.mechanism, p.grid, s.b, p.analysis,
                                              nlp.last() ? nlp.last()->analysis().points[0].q
                                                         : Eigen::VectorXd());
  std::ofstream(dir + "/summary.json") << SummaryJson(p, s, nlp, options.file).dump(2) << "\n";
  WriteAnalyses(dir + "/analyses.csv", p, final_design);
  if (!options.quiet) {
    fmt::print("{}: {} ({}) after {} iterations, {} analyses, {} adjoint solves, {:.2f} s\n",
               p.id, s.stop_reason, s.method, s.iterations, s.analyses, s.adjoint_solves,
               s.wall_seconds);
    fmt::print("  {} = {:.10g}, max constraint violation {:.2g}\n", p.cost.name(), s.cost,
               s.max_violation);
    std::string b;
    for (int k = 0; k < s.b.size(); ++k) b += fmt::format(" {}={:.8g}", p.variable_names[k], s.b[k]);
    fmt::print("  design:{}\n", b);
    for (const auto& a : s.active)
      fmt::print("  active {} = {:.3g}, multiplier {:.6g}\n", a.name, a.value, a.multiplier);
    fmt::print("  wrote {}/summary.json\n  wrote {}/analyses.csv\n", dir, dir);
  }
  if (!s.converged) {
    fmt::print(stderr, "error: {}: the optimiser did not converge ({})\n", options.file,
               s.stop_reason);
    return kExitNumericalFailure;
  }
  return kExitOk;
}

}  // namespace apps
