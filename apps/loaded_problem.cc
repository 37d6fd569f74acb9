#include "apps/loaded_problem.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "apps/model_builder.h"
#include "apps/outputs.h"
#include "apps/problem_builder.h"
#include "apps/spec_node.h"
#include "apps/problem_file.h"
#include "common/input_error.h"
#include "ocp/objective/cost_evaluation.h"
#include "ocp/problem/cost_terms.h"

namespace apps {
namespace {

class TabulatedControl : public ocp::CostControl {
 public:
  TabulatedControl(std::vector<double> t, Eigen::MatrixXd u, double t0, double tf)
      : t_(std::move(t)), u_(std::move(u)) {
    for (size_t k = 0; k < t_.size(); ++k) {
      if (t_[k] > t0 && t_[k] < tf) breakpoints_.push_back(t_[k]);
    }
    // Segment k of the integration starts at segment_begin_[k].
    segment_begin_.push_back(t0);
    segment_begin_.insert(segment_begin_.end(), breakpoints_.begin(), breakpoints_.end());
  }
  int nu() const override { return static_cast<int>(u_.rows()); }
  std::vector<double> Breakpoints() const override { return breakpoints_; }
  // Linear interpolation (and constant continuation before the first row): u is continuous at
  // every sample time, only du/dt jumps.
  bool IsContinuousAt(int breakpoint_index) const override {
    return breakpoint_index >= 0 && breakpoint_index < static_cast<int>(breakpoints_.size());
  }
  void Eval(double t, int segment, Eigen::VectorXd* u, Eigen::VectorXd* u_dot) const override {
    // The interval of the table that holds the segment, so that a breakpoint gets the one-sided
    // value of its segment.
    const double begin = segment_begin_[std::min<size_t>(segment, segment_begin_.size() - 1)];
    size_t k = std::upper_bound(t_.begin(), t_.end(), begin) - t_.begin();
    if (t_.size() == 1 || k == 0 || k >= t_.size()) {
      const size_t row = k == 0 ? 0 : t_.size() - 1;
      *u = u_.col(static_cast<Eigen::Index>(row));
      if (u_dot) u_dot->setZero(u_.rows());
      return;
    }
    const double h = t_[k] - t_[k - 1];
    const double s = (t - t_[k - 1]) / h;
    const auto a = u_.col(static_cast<Eigen::Index>(k - 1));
    const auto b = u_.col(static_cast<Eigen::Index>(k));
    *u = (1.0 - s) * a + s * b;
    if (u_dot) *u_dot = (b - a) / h;
  }
  // The table's samples.
  Eigen::MatrixXd RepresentativeInputs() const override { return u_; }

 private:
  std::vector<double> t_;
  Eigen::MatrixXd u_;
  std::vector<double> breakpoints_, segment_begin_;
};

// A value of the file so large (or small) that the model's arithmetic overflows: each body's
// weight and inverse mass and inertia, then every quantity the model computes at the initial
// state. Found here, such a value is named as bad input; found later, it surfaced as a failed
// derivative check or a non-finite integrand, blamed on the numerics.
void CheckNoOverflow(const LoadedProblem& p) {
  const ProblemSpec& spec = p.spec;
  for (const BodySpec& b : spec.bodies) {
    const std::string mass = spec.file + ": " + b.path + ".mass";
    if (!(b.mass * spec.gravity).allFinite()) {
      throw common::InputError(mass, "the weight, mass " + FormatNumber(b.mass) + " times gravity [" +
                                         FormatNumber(spec.gravity.x()) + ", " +
                                         FormatNumber(spec.gravity.y()) +
                                         "], overflows (not a finite double)");
    }
    if (!std::isfinite(1.0 / b.mass)) {
      throw common::InputError(mass, FormatNumber(b.mass) + " is too small: 1 / mass overflows");
    }
    if (!std::isfinite(1.0 / b.inertia)) {
      throw common::InputError(spec.file + ": " + b.path + ".inertia",
                               FormatNumber(b.inertia) + " is too small: 1 / inertia overflows");
    }
  }
  const dae::DescriptorModel& m = *p.model;
  dae::ModelData data = m.CreateData();
  Eigen::VectorXd u0;
  InitialGuessControl(p)->Eval(spec.t0, 0, &u0, nullptr);
  const Eigen::VectorXd q0 = p.problem.InitialPositions(), v0 = p.problem.InitialVelocities();
  m.CalcDerivatives(q0, v0, Eigen::VectorXd::Zero(m.nlambda()), u0, &data);
  auto fail = [&](const std::string& what) {
    throw common::InputError(spec.file, what + " at the initial state overflows (not a finite "
                                        "double): a value of the file is too large");
  };
  const std::vector<std::string> coordinates = m.coordinate_names();
  for (int i = 0; i < m.nq(); ++i) {
    if (!std::isfinite(data.f[i])) fail("the applied force on " + coordinates[i]);
  }
  if (!data.phi.allFinite()) fail("the constraint residual");
  for (const dae::SparseMatrix* a : {&data.phi_q, &data.phi_q_v_q, &data.f_q, &data.f_v}) {
    if (!Eigen::Map<const Eigen::VectorXd>(a->valuePtr(), a->nonZeros()).allFinite()) {
      fail("a derivative of the model's forces or constraints");
    }
  }
  if (!(0.5 * v0.cwiseProduct(m.mass_diagonal()).dot(v0) < HUGE_VAL)) fail("the kinetic energy");
}

}  // namespace

LoadedProblem LoadProblem(const std::string& file, const std::vector<std::string>& overrides) {
  LoadedProblem p;
  p.spec = ReadProblemFile(file, overrides, &p.tree);
  p.overrides = overrides;
  p.model = std::make_shared<const dae::DescriptorModel>(BuildModel(p.spec));
  p.problem = BuildProblem(p.spec, p.model);
  CheckNoOverflow(p);
  for (const std::string& name : p.spec.unused_parameters) {
    std::fprintf(stderr, "warning: %s: parameters.%s: not used by any expression\n", file.c_str(),
                 name.c_str());
  }
  return p;
}

namespace {
constexpr int kSplineSamplesPerInterval = 4;  // OutputTimes: the node and 3 points inside
}  // namespace

std::vector<double> OutputTimes(const LoadedProblem& p) { return OutputTimes(p.problem); }

std::vector<double> OutputTimes(const ocp::Problem& problem) {
  const std::vector<double> nodes = problem.MakeParameterization().nodes();
  if (problem.control.kind != ocp::ControlKind::kCubicSpline) return nodes;
  std::vector<double> t;
  for (size_t k = 0; k + 1 < nodes.size(); ++k) {
    for (int i = 0; i < kSplineSamplesPerInterval; ++i) {
      t.push_back(nodes[k] + (nodes[k + 1] - nodes[k]) * i / kSplineSamplesPerInterval);
    }
  }
  t.push_back(nodes.back());
  return t;
}

std::unique_ptr<ocp::CostControl> InitialGuessControl(const LoadedProblem& p) {
  return CoefficientControl(p, p.problem.InitialCoefficients());
}

bool IsJsonPath(const std::string& path) {
  const std::string end = ".json";
  return path.size() >= end.size() && path.compare(path.size() - end.size(), end.size(), end) == 0;
}

std::vector<std::string> DesignOverridesFromSummary(const std::string& summary) {
  std::ifstream in(summary);
  if (!in) throw common::InputError(summary, "cannot be read");
  const nlohmann::json s = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  if (s.is_discarded() || !s.is_object()) throw common::InputError(summary, "not valid JSON");
  auto format = [](double x) {
    char text[32];
    std::snprintf(text, sizeof text, "%.17g", x);
    return std::string(text);
  };
  std::vector<std::string> out;
  if (s.contains("tf") && s["tf"].is_number())
    out.push_back("horizon.start=" + format(s["tf"].get<double>()));
  if (s.contains("variables") && s["variables"].is_object()) {
    for (const auto& [name, value] : s["variables"].items()) {
      if (!value.is_number()) throw common::InputError(summary, "variables." + name + ": not a number");
      out.push_back("variables." + name + ".start=" + format(value.get<double>()));
    }
  }
  return out;
}

Eigen::VectorXd CoefficientsFromSummary(const LoadedProblem& p, const std::string& summary) {
  std::error_code ec;
  if (std::filesystem::is_directory(summary, ec)) throw common::InputError(summary, "is a directory, not a file");
  std::ifstream in(summary);
  if (!in) throw common::InputError(summary, "cannot be read");
  const nlohmann::json s = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  if (s.is_discarded()) throw common::InputError(summary, "not valid JSON");
  if (!s.is_object() || !s.contains("control") || !s["control"].is_object() ||
      !s["control"].contains("coefficients") || !s["control"]["coefficients"].is_array()) {
    throw common::InputError(summary, "control.coefficients: missing (not the summary.json of a solve)");
  }
  const nlohmann::json& control = s["control"];
  const ocp::ControlParameterization par = p.problem.MakeParameterization();
  const std::string kind = control.value("parameterization", "");
  const int intervals = control.value("intervals", -1);
  if (kind != ocp::ControlKindName(par.kind()) || intervals != par.intervals()) {
    throw common::InputError(summary, "control: " + kind + " on " + std::to_string(intervals) +
                                       " intervals, the problem has " +
                                       ocp::ControlKindName(par.kind()) + " on " +
                                       std::to_string(par.intervals()));
  }
  std::vector<double> c;
  for (const nlohmann::json& x : control["coefficients"]) {
    if (!x.is_number()) throw common::InputError(summary, "control.coefficients: not a number");
    c.push_back(x.get<double>());
  }
  if (static_cast<int>(c.size()) != par.num_parameters()) {
    throw common::InputError(summary, "control.coefficients: " + std::to_string(c.size()) +
                                       " values, the problem has " +
                                       std::to_string(par.num_parameters()));
  }
  return Eigen::Map<const Eigen::VectorXd>(c.data(), static_cast<Eigen::Index>(c.size()));
}

std::unique_ptr<ocp::CostControl> CoefficientControl(const LoadedProblem& p,
                                                         const Eigen::VectorXd& c) {
  // ParameterizedControl keeps a reference to its parameterisation: own both.
  struct Owning : ocp::CostControl {
    Owning(ocp::ControlParameterization par, Eigen::VectorXd c)
        : parameterization(std::move(par)), control(parameterization, std::move(c)) {}
    int nu() const override { return control.nu(); }
    std::vector<double> Breakpoints() const override { return control.Breakpoints(); }
    bool IsContinuousAt(int i) const override { return control.IsContinuousAt(i); }
    void Eval(double t, int s, Eigen::VectorXd* u, Eigen::VectorXd* u_dot) const override {
      control.Eval(t, s, u, u_dot);
    }
    Eigen::MatrixXd RepresentativeInputs() const override {
      return control.RepresentativeInputs();
    }
    ocp::ControlParameterization parameterization;
    ocp::ParameterizedControl control;
  };
  return std::make_unique<Owning>(p.problem.MakeParameterization(), c);
}

std::unique_ptr<ocp::CostControl> TabulatedControlFromCsv(const LoadedProblem& p,
                                                              const std::string& csv) {
  const CsvTable table = ReadCsv(csv);
  const int tcol = table.Column("t");
  if (tcol < 0) throw common::InputError(csv, "no column 't'");
  if (table.rows.empty()) throw common::InputError(csv, "no rows");
  // Every sample time inside the horizon is a breakpoint of the integration, so two of them
  // closer than this cannot be told apart by IDAS; closer still, the linear pieces' rates
  // (u_k - u_{k-1}) / h overflow.
  const double min_spacing = 1e-12 * std::max({1.0, std::abs(p.spec.t0), std::abs(p.spec.tf)});
  std::vector<double> t;
  for (const auto& row : table.rows) {
    if (!t.empty() && !(row[tcol] > t.back())) {
      throw common::InputError(csv, "t must increase, got " + FormatNumber(row[tcol]) +
                                     " after " + FormatNumber(t.back()));
    }
    if (!t.empty() && row[tcol] - t.back() < min_spacing) {
      throw common::InputError(csv, "t increases by " + FormatNumber(row[tcol] - t.back()) +
                                     " after " + FormatNumber(t.back()) + ", less than " +
                                     FormatNumber(min_spacing) +
                                     ": sample times this close cannot be integrated");
    }
    t.push_back(row[tcol]);
  }
  const std::vector<std::string> inputs = p.spec.InputNames();
  Eigen::MatrixXd u(inputs.size(), table.rows.size());
  for (size_t j = 0; j < inputs.size(); ++j) {
    const int col = table.Column(inputs[j]);
    if (col < 0) {
      throw common::InputError(csv, "no column for input '" + inputs[j] + "' of " + p.spec.file);
    }
    for (size_t k = 0; k < table.rows.size(); ++k) u(j, k) = table.rows[k][col];
    for (size_t k = 1; k < table.rows.size(); ++k) {
      if (!std::isfinite((u(j, k) - u(j, k - 1)) / (t[k] - t[k - 1]))) {
        throw common::InputError(csv, "input '" + inputs[j] + "' changes from " +
                                          FormatNumber(u(j, k - 1)) + " to " +
                                          FormatNumber(u(j, k)) + " between t = " +
                                          FormatNumber(t[k - 1]) + " and " + FormatNumber(t[k]) +
                                          ": its rate overflows");
      }
    }
  }
  return std::make_unique<TabulatedControl>(std::move(t), std::move(u), p.spec.t0, p.spec.tf);
}

SimulationResult Simulate(const LoadedProblem& p, const ocp::CostControl& u) {
  const auto start = std::chrono::steady_clock::now();
  SimulationResult r;
  const ocp::CostEvaluation e = WithFile(p.spec.file, [&]() {
    return ocp::EvaluateCost(p.problem, p.spec.solver.options.integrator, u, OutputTimes(p),
                             &r.trajectory);
  });
  // An initial state the constraints cannot absorb is the file's fault (exit 2), not a failed
  // simulation.
  if (!e.integrated) throw common::InputError(p.spec.file, e.message);
  r.ok = e.ok;
  r.message = e.message;
  r.initial = e.initial;
  if (e.evaluated) {
    r.running_cost = e.running_cost;
    r.terminal_cost = e.terminal_cost;
    r.cost = e.cost;
    r.max_constraint_violation = r.trajectory.MaxConstraintViolation();
  }
  r.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

}  // namespace apps
