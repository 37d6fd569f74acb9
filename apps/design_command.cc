// dmoc design FILE: solve a mechanism design problem (docs/mechanism-design.md) with the
// gradient projection or IPOPT and write summary.json and analyses.csv (the final design's
// analyses over the input grid).
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "apps/commands.h"
#include "apps/design_file.h"
#include "apps/design_core.h"
#include "apps/design_plots.h"
#include "apps/outputs.h"
#include "common/input_error.h"
#include "optim/constrained_minimizer.h"
#include "design/design_nlp.h"

namespace apps {

namespace {

nlohmann::json SummaryJson(const design::DesignProblem& p, const optim::MinimizerSummary& s,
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

}  // namespace

std::string AnalysesCsv(const design::DesignProblem& p, const design::DesignEvaluation& e) {
  std::ostringstream out;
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
  return out.str();
}

namespace {

// Largest |adjoint - central difference| over the design variables, relative to the gradient's
// size but at least 1e-3 max(1, |psi|), above the differences' rounding noise (a gradient that
// vanishes, as DS-5's bearing force at joint 1 does at the start design, is compared absolutely),
// for one scalar (grid index j, or -1).
double GradientError(const design::DesignProblem& p, design::DesignEvaluation* e,
                     const design::Functional& f, int j) {
  const Eigen::VectorXd adjoint = j < 0 ? e->Gradient(f) : e->PointGradient(f, j);
  const Eigen::VectorXd q0 = e->analysis().points[0].q;
  Eigen::VectorXd fd(adjoint.size());
  for (int k = 0; k < adjoint.size(); ++k) {
    const double h = 1e-6 * std::max(1.0, std::abs(e->b()[k]));
    double values[2];
    for (int side = 0; side < 2; ++side) {
      Eigen::VectorXd b = e->b();
      b[k] += side == 0 ? h : -h;
      const design::DesignEvaluation ek(p.mechanism, p.grid, b, p.analysis, q0);
      values[side] = j < 0 ? ek.Value(f) : ek.PointValues(f)[j];
    }
    fd[k] = (values[0] - values[1]) / (2 * h);
  }
  const double value = j < 0 ? e->Value(f) : e->PointValues(f)[j];
  const double scale = std::max({adjoint.cwiseAbs().maxCoeff(), fd.cwiseAbs().maxCoeff(),
                                 1e-3 * std::max(1.0, std::abs(value))});
  return (adjoint - fd).cwiseAbs().maxCoeff() / scale;
}

}  // namespace

int RunDesignCheck(const RunOptions& options) {
  return DesignCheck(ReadDesignFile(options.file, options.overrides), options.file,
                     options.gradient, stdout);
}

int DesignCheck(const design::DesignProblem& p, const std::string& file, bool gradient,
                std::FILE* out) {
  design::DesignEvaluation e(p.mechanism, p.grid, p.start, p.analysis);
  const auto& m = e.data();
  fmt::print(out, "design {} ({}): {} bodies, {} joints, {} drivers, {} points\n", p.id, file,
             m.bodies.size(), m.joints.size(), m.drivers.size(), m.points.size());
  for (int k = 0; k < p.num_variables(); ++k)
    fmt::print(out, "  {:<8} start {:<12.8g} bounds [{:g}, {:g}]\n", p.variable_names[k], p.start[k],
               p.lower[k], p.upper[k]);
  fmt::print(out, "input grid: {} points from {:.6g}, {} ({}), alpha' = {:g}\n", p.grid.alphas.size(),
             p.grid.alphas.front(), p.grid.periodic ? "periodic" : "end points included",
             p.grid.periodic ? "periodic trapezoid" : "trapezoid", p.grid.rates.alpha_rate);
  std::vector<std::pair<const design::Functional*, std::string>> all{{&p.cost, "cost"}};
  for (const auto& c : p.constraints)
    all.push_back({&c.functional, c.equality ? "= 0" : "<= 0"});
  double worst = 0.0;
  for (const auto& [f, role] : all) {
    const bool grid = f->kind() == design::FunctionalKind::kGridPoint;
    const double value = grid ? e.PointValues(*f).maxCoeff() : e.Value(*f);
    std::string line = fmt::format("  {:<20} {:<5} {} {:.10g}", f->name(), role,
                                   grid ? "max over the grid" : "value", value);
    if (gradient) {
      double error = 0.0;
      if (grid) {
        for (int j = 0; j < static_cast<int>(p.grid.alphas.size()); ++j)
          error = std::max(error, GradientError(p, &e, *f, j));
      } else {
        error = GradientError(p, &e, *f, -1);
      }
      worst = std::max(worst, error);
      line += fmt::format("   adjoint vs central differences {:.2g}", error);
    }
    fmt::print(out, "{}\n", line);
  }
  if (gradient) {
    constexpr double kTolerance = 1e-5;
    fmt::print(out, "gradient check: largest relative difference {:.2g} ({} {:g})\n", worst,
               worst <= kTolerance ? "within" : "above", kTolerance);
    if (worst > kTolerance) return kExitNumericalFailure;
  }
  return kExitOk;
}

DesignOutcome SolveDesign(const design::DesignProblem& p, const std::string& file,
                          const std::string& method, int max_iterations) {
  optim::MinimizerOptions o;
  if (method == "ipopt") {
    if (!optim::HaveIpopt())
      throw common::InputError("--method ipopt", "dmoc was built without IPOPT");
    o.method = optim::MinimizerMethod::kIpopt;
  } else if (method != "gradient_projection") {
    throw common::InputError("--method " + method, "expected gradient_projection or ipopt");
  }
  o.scale = p.scale;
  o.max_iterations = max_iterations;
  design::MechanismDesignNlp nlp(p);
  DesignOutcome out;
  out.summary = optim::Minimize(&nlp, o);
  const optim::MinimizerSummary& s = out.summary;
  if (s.b.size() != p.num_variables() ||
      (s.constraint_values.size() == 0 && !nlp.constraints().empty())) {
    out.error = s.stop_reason;
    return out;
  }
  const design::DesignEvaluation final_design(p.mechanism, p.grid, s.b, p.analysis,
                                              nlp.last() ? nlp.last()->analysis().points[0].q
                                                         : Eigen::VectorXd());
  out.json = SummaryJson(p, s, nlp, file);
  out.analyses_csv = AnalysesCsv(p, final_design);
  out.q0 = final_design.analysis().points[0].q;
  out.ok = true;
  return out;
}

std::vector<std::string> WriteDesignOutputs(const std::string& dir, const design::DesignProblem& p,
                                            const DesignFileExtras& extras,
                                            const DesignOutcome& outcome, bool plot,
                                            ImageFormat format) {
  std::filesystem::create_directories(dir);
  WriteFileAtomically(dir + "/summary.json", outcome.json.dump(2) + "\n");
  WriteFileAtomically(dir + "/analyses.csv", outcome.analyses_csv);
  std::vector<std::string> files{dir + "/summary.json", dir + "/analyses.csv"};
  if (plot) {
    for (const std::string& f :
         WriteDesignPlots(dir, p, extras, outcome.summary.b, outcome.q0, format))
      files.push_back(f);
  }
  return files;
}

int RunDesign(const DesignRunOptions& options) {
  if (!options.plot && !options.format.empty()) throw common::InputError("--format", "needs --plot");
  const ImageFormat format =
      options.format.empty() ? ImageFormat::kPng : ParseImageFormat(options.format);
  DesignFileExtras extras;
  const design::DesignProblem p = ReadDesignFile(options.file, options.overrides, &extras);
  const DesignOutcome outcome = SolveDesign(p, options.file, options.method, options.max_iterations);
  const optim::MinimizerSummary& s = outcome.summary;
  if (!outcome.ok) {
    fmt::print(stderr, "error: {}: {}\n", options.file, outcome.error);
    return kExitNumericalFailure;
  }
  const std::string dir = options.out.empty() ? "out/" + p.id : options.out;
  const std::vector<std::string> files =
      WriteDesignOutputs(dir, p, extras, outcome, options.plot, format);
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
    for (const auto& f : files) fmt::print("  wrote {}\n", f);
  }
  if (!s.converged) {
    fmt::print(stderr, "error: {}: the optimiser did not converge ({})\n", options.file,
               s.stop_reason);
    return kExitNumericalFailure;
  }
  return kExitOk;
}

}  // namespace apps
