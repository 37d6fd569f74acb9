// dmoc check FILE: what the file builds, and whether it is sound, before anything is solved.
#include <cmath>
#include <cstdio>

#include <Eigen/Dense>
#include <fmt/format.h>

#include "apps/commands.h"
#include "apps/loaded_problem.h"
#include "apps/model_builder.h"
#include "apps/spec_node.h"
#include "dae/derivative_checker.h"
#include "ocp/control_parameterization.h"
#include "ocp/gradient_check.h"
#include "ocp/ocp_objective.h"

namespace apps {
namespace {

// Above this the derivative checker's worst relative entry means a wrong Jacobian: its own
// error is far below (O(h^4) truncation with h = 1e-3, derivative_checker.h).
constexpr double kDerivativeTolerance = 1e-6;
// At the files' tolerances (rtol ~1e-9) the adjoint gradient is good to ~1e-7 (README).
constexpr double kGradientTolerance = 1e-5;
constexpr double kTaylorSlopeTolerance = 0.3;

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

}  // namespace

int RunCheck(const RunOptions& options) {
  const LoadedProblem p = LoadProblem(options.file, options.overrides);
  const ProblemSpec& s = p.spec;
  const dae::DescriptorModel& model = *p.model;
  fmt::print("problem {} ({})\n", s.name, s.file);
  if (!s.description.empty()) fmt::print("  {}\n", s.description);
  for (const std::string& o : p.overrides) fmt::print("  --set {}\n", o);

  fmt::print("bodies ({}):\n", s.bodies.size());
  for (const BodySpec& b : s.bodies) {
    fmt::print("  {:<12} mass {:<10.6g} inertia {:<10.6g} q0 = ({:.6g}, {:.6g}, {:.6g})  "
               "v0 = ({:.6g}, {:.6g}, {:.6g})\n",
               b.name, b.mass, b.inertia, b.position.x(), b.position.y(), b.angle,
               b.velocity.x(), b.velocity.y(), b.angular_velocity);
  }
  fmt::print("coordinates ({}): {}\n", model.nq(), Join(model.coordinate_names()));
  fmt::print("constraints ({}, {}):\n", Count(s.joints.size(), "joint"),
             Count(model.nlambda(), "equation"));
  for (int k = 0; k < model.num_constraints(); ++k) {
    const JointSpec& j = s.joints[k];
    std::string between = j.type == JointType::kLinear ? "" : j.body + " - " + j.other;
    std::vector<std::string> names;
    for (const std::string& suffix : model.constraint(k).multiplier_suffixes()) {
      names.push_back(j.name + "." + suffix);
    }
    fmt::print("  {:<12} {:<14} {:<20} multipliers {}\n", j.name, JointTypeName(j.type), between,
               Join(names));
  }
  if (!s.forces.empty()) {
    fmt::print("force elements ({}):\n", s.forces.size());
    for (const ForceSpec& f : s.forces) {
      fmt::print("  {:<12} {:<14} {} - {}\n", f.name, ForceTypeName(f.type), f.body, f.other);
    }
  }
  fmt::print("inputs ({}):\n", s.inputs.size());
  for (const InputSpec& in : s.inputs) {
    fmt::print("  {:<12} {:<8} on {}{}\n", in.name, InputKindName(in.kind), in.body,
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
  fmt::print("degrees of freedom: {} coordinates - {} independent constraints = {}\n", model.nq(),
             rank, model.nq() - rank);
  fmt::print("constraint Jacobian at q0: rank {} of {} ({}), singular values {:.4g} .. {:.4g}\n",
             rank, jac.rows(), rank == jac.rows() ? "full row rank" : "RANK DEFICIENT", smallest,
             largest);

  // Initial-state consistency: residuals as given, then the projection.
  Eigen::VectorXd phi_dot = jac * v0;
  fmt::print("initial state as given: |Phi(q0)| = {:.3g}, |Phi_q v0| = {:.3g}\n",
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
  fmt::print("made consistent (held: {}): largest change {} by {:.3g}, {} by {:.3g}\n",
             s.initial_state.hold.empty() ? "none" : Join(s.initial_state.hold), qn[iq], dq,
             vn[iv], dv);
  const std::vector<std::string> ln = model.multiplier_names();
  std::string lambdas;
  for (Eigen::Index i = 0; i < x0.lambda.size(); ++i) {
    lambdas += fmt::format("{}{} = {:.6g}", i ? ", " : "", ln[i], x0.lambda[i]);
  }
  fmt::print("multipliers at t0: {}\n", lambdas.empty() ? "none" : lambdas);

  // Analytic Jacobians against differences, at the consistent initial state.
  Eigen::VectorXd u_t0;
  guess->Eval(s.t0, 0, &u_t0, nullptr);
  const dae::DerivativeCheckResult check =
      dae::CheckModelDerivatives(model, x0.q, x0.v, x0.lambda, u_t0);
  const dae::BlockCheck* worst = check.worst();
  const bool derivatives_ok = check.max_error <= kDerivativeTolerance;
  fmt::print("derivative check at t0: max relative error {:.2g}{} ({})\n", check.max_error,
             worst ? fmt::format(" in {}[{}, {}]", worst->block, worst->row_name, worst->col_name)
                   : "",
             derivatives_ok ? "ok" : "FAILED");
  if (!derivatives_ok) fmt::print("{}", check.log);

  const ocp::ControlParameterization par = p.problem.MakeParameterization();
  fmt::print("control: {}, {} intervals on [{}, {}], {} coefficients\n",
             ocp::ControlKindName(par.kind()), par.intervals(), FormatNumber(s.t0),
             FormatNumber(s.tf), par.num_parameters());
  fmt::print("cost terms: {} running, {} terminal\n", s.running_cost.size(),
             s.terminal_cost.size());
  if (!derivatives_ok) {
    fmt::print(stderr, "error: {}: the model's analytic derivatives disagree with differences "
                       "(max relative error {:.2g})\n", s.file, check.max_error);
    return kExitNumericalFailure;
  }
  if (options.gradient) {
    // The adjoint gradient at the initial guess against central differences of J (a spread of
    // at most 8 coefficients, to keep it quick) and the Taylor remainder along a smooth direction.
    ocp::OcpObjective objective(p.problem, s.solver.options.integrator);
    ocp::GradientCheckOptions gc;
    const int n = objective.num_parameters();
    for (int k = 0; k < std::min(n, 8); ++k) gc.components.push_back(k * (n - 1) / std::max(1, std::min(n, 8) - 1));
    const ocp::GradientCheckReport report =
        ocp::CheckGradient(&objective, p.problem.InitialCoefficients(), gc);
    if (!report.ok) {
      fmt::print(stderr, "error: {}: gradient check: {}\n", s.file, report.error);
      return kExitNumericalFailure;
    }
    fmt::print("{}", report.log);
    const bool gradient_ok = report.max_relative_error <= kGradientTolerance &&
                             std::abs(report.taylor_slope - 2.0) <= kTaylorSlopeTolerance;
    fmt::print("gradient check at the initial guess: max relative error {:.2g}, Taylor slope "
               "{:.3f} ({})\n", report.max_relative_error, report.taylor_slope,
               gradient_ok ? "ok" : "FAILED");
    if (!gradient_ok) {
      fmt::print(stderr, "error: {}: the adjoint gradient disagrees with finite differences "
                         "(max relative error {:.2g}, Taylor slope {:.3f})\n",
                 s.file, report.max_relative_error, report.taylor_slope);
      return kExitNumericalFailure;
    }
  }
  fmt::print("check: ok\n");
  return kExitOk;
}

}  // namespace apps
