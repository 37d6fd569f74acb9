// dmoc check FILE: what the file builds, and whether it is sound, before anything is solved.
#include <cmath>
#include <cstdio>
#include <memory>

#include <Eigen/Dense>
#include <fmt/format.h>

#include "apps/commands.h"
#include "apps/design_file.h"
#include "apps/loaded_problem.h"
#include "apps/model_builder.h"
#include "apps/problem_family.h"
#include "apps/spec_node.h"
#include "dae/derivative_checker.h"
#include "ocp/problem/control_parameterization.h"
#include "ocp/objective/gradient_check.h"
#include "ocp/objective/ocp_objective.h"
#include "ocp/objective/parametric_objective.h"

namespace apps {
namespace {

// Above this the derivative checker's worst relative entry means a wrong Jacobian: its own
// error is far below (O(h^4) truncation with h = 1e-3, derivative_checker.h).
constexpr double kDerivativeTolerance = 1e-6;
// At the files' tolerances (rtol ~1e-9) the adjoint gradient is good to ~1e-7
// (docs/design.md §4.5).
constexpr double kGradientTolerance = 1e-5;
constexpr double kTaylorSlopeTolerance = 0.3;
// The differences are taken at most at this rtol (atol scaled alike) and with a restart at
// every control node: J is smooth in c only to about its integration error, which central
// differences divide by their step, and without restarts that error varies far more with c
// (docs/benchmarks.md §4). The file's own integration is then compared with that checked
// gradient.
constexpr double kGradientCheckRtol = 1e-11;
// A gradient below this times max(1, |J|) vanishes (u* = 0 given as the guess: SM-1a, PD-2a):
// there is nothing to divide by, and the check compares absolutely.
constexpr double kVanishingGradient = 1e-8;

const char* JointTypeName(JointType t) {
  switch (t) {
    case JointType::kRevolute: return "revolute";
    case JointType::kTranslational: return "translational";
    case JointType::kLinear: return "linear";
  }
  return "?";
}

const char* ForceTypeName(ForceType t) {
  switch (t) {
    case ForceType::kSpring: return "spring";
    case ForceType::kDamper: return "damper";
    case ForceType::kTorsional: return "torsional";
  }
  return "?";
}

const char* InputKindName(dae::InputKind k) {
  switch (k) {
    case dae::InputKind::kForceX: return "force_x";
    case dae::InputKind::kForceY: return "force_y";
    case dae::InputKind::kTorque: return "torque";
  }
  return "?";
}

// "1 joint", "2 joints".
std::string Count(size_t n, const std::string& what) {
  return std::to_string(n) + " " + what + (n == 1 ? "" : "s");
}

std::string Join(const std::vector<std::string>& names) {
  std::string s;
  for (size_t i = 0; i < names.size(); ++i) s += (i ? " " : "") + names[i];
  return s;
}

// check --gradient: the adjoint gradient at the initial guess against central differences of J
// (a spread of at most 8 coefficients, to keep it quick) and the Taylor remainder along a
// smooth direction, at tight tolerances with restarts (kGradientCheckRtol); then the gradient
// of the file's own integration against the checked one.
int RunGradientCheck(const LoadedProblem& p, std::FILE* out, std::FILE* err) {
  const ProblemSpec& s = p.spec;
  const dae::IntegratorOptions& file_integrator = s.solver.options.integrator;
  dae::IntegratorOptions integrator = file_integrator;
  const double factor = std::min(1.0, kGradientCheckRtol / integrator.rtol);
  integrator.rtol *= factor;
  integrator.atol *= factor;
  integrator.restart_at_continuous_breakpoints = true;
  fmt::print(out, "gradient check integrated at rtol {:.2g}, atol {:.2g}, a restart at every node\n",
             integrator.rtol, integrator.atol);
  // With design variables or a free final time: z = [c, tf, p] of the family of problems
  // (docs/free-time-and-codesign.md), its design components all checked.
  std::unique_ptr<FileProblemFamily> family;
  if (FileProblemFamily::Needed(s)) family = std::make_unique<FileProblemFamily>(p.tree, s.file, s);
  auto make_objective = [&](const dae::IntegratorOptions& io) -> std::unique_ptr<ocp::Objective> {
    if (family)
      return std::make_unique<ocp::ParametricObjective>(family.get(), family->Space(), s.tf, io);
    return std::make_unique<ocp::OcpObjective>(p.problem, io);
  };
  const std::unique_ptr<ocp::Objective> objective = make_objective(integrator);
  ocp::GradientCheckOptions gc;
  // h = 3e-2 (Richardson keeps the truncation O(h^4)) and a Taylor test over three decades that
  // stops at e = 1e-3, where the remainder is still far above J's noise.
  gc.fd_step = 3e-2;
  gc.taylor_steps = {1.0, 0.3, 0.1, 0.03, 0.01, 0.003, 0.001};
  const int n = objective->num_parameters();
  const int nc = p.problem.MakeParameterization().num_parameters();
  const int checked = std::min(nc, 8);
  for (int k = 0; k < checked; ++k) gc.components.push_back(k * (nc - 1) / std::max(1, checked - 1));
  for (int k = nc; k < n; ++k) gc.components.push_back(k);
  const Eigen::VectorXd c =
      family ? static_cast<ocp::ParametricObjective*>(objective.get())->Start()
             : p.problem.InitialCoefficients();
  const ocp::GradientCheckReport report = ocp::CheckGradient(objective.get(), c, gc);
  if (!report.ok) {
    fmt::print(err, "error: {}: gradient check: {}\n", s.file, report.error);
    return kExitNumericalFailure;
  }
  fmt::print(out, "{}", report.log);

  double largest = report.gradient.lpNorm<Eigen::Infinity>();
  for (int k : report.components) largest = std::max(largest, std::abs(report.fd_gradient[k]));
  const double vanishing = kVanishingGradient * std::max(1.0, std::abs(report.cost));
  const bool stationary = largest <= vanishing;
  const bool slope_ok = std::abs(report.taylor_slope - 2.0) <= kTaylorSlopeTolerance;
  const bool gradient_ok = (stationary || report.max_relative_error <= kGradientTolerance) && slope_ok;
  if (stationary) {
    fmt::print(out, "gradient check at the initial guess: the gradient vanishes (max |dJ/dc| and its "
               "differences {:.2g} <= {:.2g}), Taylor slope {:.3f} ({})\n",
               largest, vanishing, report.taylor_slope, gradient_ok ? "ok" : "FAILED");
  } else {
    fmt::print(out, "gradient check at the initial guess: max relative error {:.2g}, Taylor slope "
               "{:.3f} ({})\n", report.max_relative_error, report.taylor_slope,
               gradient_ok ? "ok" : "FAILED");
  }
  if (!gradient_ok) {
    fmt::print(err, "error: {}: the adjoint gradient disagrees with finite differences "
                       "(max relative error {:.2g}, Taylor slope {:.3f})\n",
               s.file, report.max_relative_error, report.taylor_slope);
    return kExitNumericalFailure;
  }

  // What the solver gets: the file's tolerances (and node crossings).
  const std::unique_ptr<ocp::Objective> file_objective = make_objective(file_integrator);
  double cost = 0.0;
  Eigen::VectorXd gradient;
  std::string error;
  if (!file_objective->Evaluate(c, &cost, &gradient, &error)) {
    fmt::print(err, "error: {}: gradient at the file's tolerances: {}\n", s.file, error);
    return kExitNumericalFailure;
  }
  const double difference = (gradient - report.gradient).lpNorm<Eigen::Infinity>() /
                            std::max(largest, vanishing);
  const bool file_ok = difference <= kGradientTolerance;
  fmt::print(out, "the file's integration (rtol {:.2g}, {}) gives it within {:.2g} ({})\n",
             file_integrator.rtol,
             file_integrator.restart_at_continuous_breakpoints ? "restarts at the nodes"
                                                               : "across continuous nodes",
             difference, file_ok ? "ok" : "FAILED");
  if (!file_ok) {
    fmt::print(err, "error: {}: the gradient at the file's tolerances is {:.2g} off the "
                       "checked one; tighten solver.integrator.rtol\n", s.file, difference);
    return kExitNumericalFailure;
  }
  return kExitOk;
}

}  // namespace

int RunCheck(const RunOptions& options) {
  if (IsDesignFile(options.file)) return RunDesignCheck(options);
  return CheckLoaded(LoadProblem(options.file, options.overrides), options.gradient, stdout,
                     stderr);
}

int CheckLoaded(const LoadedProblem& p, bool gradient, std::FILE* out, std::FILE* err) {
  const ProblemSpec& s = p.spec;
  const dae::DescriptorModel& model = *p.model;
  fmt::print(out, "problem {} ({})\n", s.name, s.file);
  if (!s.description.empty()) fmt::print(out, "  {}\n", s.description);
  for (const std::string& o : p.overrides) fmt::print(out, "  --set {}\n", o);

  fmt::print(out, "bodies ({}):\n", s.bodies.size());
  for (const BodySpec& b : s.bodies) {
    fmt::print(out, "  {:<12} mass {:<10.6g} inertia {:<10.6g} q0 = ({:.6g}, {:.6g}, {:.6g})  "
               "v0 = ({:.6g}, {:.6g}, {:.6g})\n",
               b.name, b.mass, b.inertia, b.position.x(), b.position.y(), b.angle,
               b.velocity.x(), b.velocity.y(), b.angular_velocity);
  }
  fmt::print(out, "coordinates ({}): {}\n", model.nq(), Join(model.coordinate_names()));
  fmt::print(out, "constraints ({}, {}):\n", Count(s.joints.size(), "joint"),
             Count(model.nlambda(), "equation"));
  for (int k = 0; k < model.num_constraints(); ++k) {
    const JointSpec& j = s.joints[k];
    std::string between = j.type == JointType::kLinear ? "" : j.body + " - " + j.other;
    std::vector<std::string> names;
    for (const std::string& suffix : model.constraint(k).multiplier_suffixes()) {
      names.push_back(j.name + "." + suffix);
    }
    fmt::print(out, "  {:<12} {:<14} {:<20} multipliers {}\n", j.name, JointTypeName(j.type), between,
               Join(names));
  }
  if (!s.forces.empty()) {
    fmt::print(out, "force elements ({}):\n", s.forces.size());
    for (const ForceSpec& f : s.forces) {
      fmt::print(out, "  {:<12} {:<14} {} - {}\n", f.name, ForceTypeName(f.type), f.body, f.other);
    }
  }
  fmt::print(out, "inputs ({}):\n", s.inputs.size());
  for (const InputSpec& in : s.inputs) {
    fmt::print(out, "  {:<12} {:<8} on {}{}\n", in.name, InputKindName(in.kind), in.body,
               in.reaction_body.empty() ? "" : ", reaction on " + in.reaction_body);
  }

  // Rank and conditioning of Phi_q at q0 (Finalize already refused a rank-deficient set).
  dae::ModelData data = model.CreateData();
  const Eigen::VectorXd q0 = model.InitialPositions(), v0 = model.InitialVelocities();
  const Eigen::VectorXd u0 = Eigen::VectorXd::Zero(model.nu());
  model.CalcDerivatives(q0, v0, Eigen::VectorXd::Zero(model.nlambda()), u0, &data);
  const Eigen::MatrixXd jac = Eigen::MatrixXd(data.phi_q);
  int rank = 0;
  double smallest = 0.0, largest = 0.0;
  if (jac.rows() > 0) {
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(jac);
    const Eigen::VectorXd sv = svd.singularValues();
    largest = sv[0];
    smallest = sv[sv.size() - 1];
    for (Eigen::Index i = 0; i < sv.size(); ++i) rank += sv[i] > 1e-10 * std::max(1.0, largest);
  }
  fmt::print(out, "degrees of freedom: {} coordinates - {} independent constraints = {}\n", model.nq(),
             rank, model.nq() - rank);
  fmt::print(out, "constraint Jacobian at q0: rank {} of {} ({}), singular values {:.4g} .. {:.4g}\n",
             rank, jac.rows(), rank == jac.rows() ? "full row rank" : "RANK DEFICIENT", smallest,
             largest);

  // Initial-state consistency: residuals as given, then the projection.
  Eigen::VectorXd phi_dot = jac * v0;
  fmt::print(out, "initial state as given: |Phi(q0)| = {:.3g}, |Phi_q v0| = {:.3g}\n",
             data.phi.size() ? data.phi.cwiseAbs().maxCoeff() : 0.0,
             phi_dot.size() ? phi_dot.cwiseAbs().maxCoeff() : 0.0);
  const auto guess = InitialGuessControl(p);
  dae::ForwardIntegrator integrator(model, s.solver.options.integrator);
  const dae::ConsistentState x0 = WithFile(s.file, [&]() {
    return integrator.MakeConsistent(s.t0, p.problem.InitialPositions(),
                                     p.problem.InitialVelocities(), *guess, p.problem.held_q,
                                     p.problem.held_v, s.initial_state.max_correction);
  });
  const std::vector<std::string> qn = model.coordinate_names(), vn = model.velocity_names();
  Eigen::Index iq = 0, iv = 0;
  const double dq = (x0.q - p.problem.InitialPositions()).cwiseAbs().maxCoeff(&iq);
  const double dv = (x0.v - p.problem.InitialVelocities()).cwiseAbs().maxCoeff(&iv);
  fmt::print(out, "made consistent (held: {}): largest change {} by {:.3g}, {} by {:.3g}\n",
             s.initial_state.hold.empty() ? "none" : Join(s.initial_state.hold), qn[iq], dq,
             vn[iv], dv);
  const std::vector<std::string> ln = model.multiplier_names();
  std::string lambdas;
  for (Eigen::Index i = 0; i < x0.lambda.size(); ++i) {
    lambdas += fmt::format("{}{} = {:.6g}", i ? ", " : "", ln[i], x0.lambda[i]);
  }
  fmt::print(out, "multipliers at t0: {}\n", lambdas.empty() ? "none" : lambdas);

  // Analytic Jacobians against differences, at the consistent initial state.
  Eigen::VectorXd u_t0;
  guess->Eval(s.t0, 0, &u_t0, nullptr);
  const dae::DerivativeCheckResult check =
      dae::CheckModelDerivatives(model, x0.q, x0.v, x0.lambda, u_t0);
  const dae::BlockCheck* worst = check.worst();
  const bool derivatives_ok = check.max_error <= kDerivativeTolerance;
  fmt::print(out, "derivative check at t0: max relative error {:.2g}{} ({})\n", check.max_error,
             worst ? fmt::format(" in {}[{}, {}]", worst->block, worst->row_name, worst->col_name)
                   : "",
             derivatives_ok ? "ok" : "FAILED");
  if (!derivatives_ok) fmt::print(out, "{}", check.log);

  const ocp::ControlParameterization par = p.problem.MakeParameterization();
  fmt::print(out, "control: {}, {} intervals on [{}, {}], {} coefficients\n",
             ocp::ControlKindName(par.kind()), par.intervals(), FormatNumber(s.t0),
             FormatNumber(s.tf), par.num_parameters());
  fmt::print(out, "cost terms: {} running, {} terminal\n", s.running_cost.size(),
             s.terminal_cost.size());
  if (!derivatives_ok) {
    fmt::print(err, "error: {}: the model's analytic derivatives disagree with differences "
                       "(max relative error {:.2g})\n", s.file, check.max_error);
    return kExitNumericalFailure;
  }
  if (gradient) {
    const int status = RunGradientCheck(p, out, err);
    if (status != kExitOk) return status;
  }
  fmt::print(out, "check: ok\n");
  return kExitOk;
}

}  // namespace apps
