// Cost of one forward simulation as ocp::Solve runs it: the catalogue models (PD-2b, MP-3b,
// CH-N), a piecewise-linear control on a uniform grid, the running cost u^2 + w |lambda|^2 as an
// error-controlled quadrature, the problem files' tolerances (GGL, rtol 1e-9, atol 1e-11).
// Prints wall time per solve (best of several), steps, residual and Jacobian evaluations.
//
//   forward_cost [--case NAME] [--control zero|swing] [--intervals N] [--repeat R]
//                [--rtol X] [--atol X] [--merge] [--record]
//                [--quadrature augmented|dae-augmented|idas|none]
//                [--max-order K] [--no-step-scaling] [--multiplier-atol-factor X]
//                [--velocity-atol-factor X] [--formulation ggl|index3]
//                [--quadrature-across-segments]
// NAME: pd-2b, mp-3b, ch-N (default: all of pd-2b mp-3b ch-2 .. ch-64). --merge integrates
// across the continuous breakpoints of the control (restart_at_continuous_breakpoints = false).
// Under callgrind use --repeat 1.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "testing/catalogue_models.h"
#include "dae/augmented_solver.h"
#include "dae/forward_integrator.h"
#include "ocp/adjoint/augmented_system.h"

namespace {

// u on [t_k, t_k+1] linear between the node values c_k, c_k+1 (columns of c).
class PiecewiseLinear : public dae::ControlFunction {
 public:
  PiecewiseLinear(double t0, double tf, Eigen::MatrixXd c)
      : t0_(t0), h_((tf - t0) / (c.cols() - 1)), c_(std::move(c)) {}
  int nu() const override { return static_cast<int>(c_.rows()); }
  std::vector<double> Breakpoints() const override {
    std::vector<double> b;
    for (Eigen::Index k = 1; k + 1 < c_.cols(); ++k) b.push_back(t0_ + h_ * k);
    return b;
  }
  bool IsContinuousAt(int) const override { return true; }
  void Eval(double t, int segment, Eigen::VectorXd* u, Eigen::VectorXd* u_dot) const override {
    // segment = interval index when restarting at every node; with merged segments the
    // interval is found from t (the right one at a node, the integrator only asks there for
    // the right limit).
    int k = static_cast<int>(std::floor((t - t0_) / h_));
    k = std::max(0, std::min<int>(k, static_cast<int>(c_.cols()) - 2));
    (void)segment;
    const double s = (t - (t0_ + h_ * k)) / h_;
    *u = (1.0 - s) * c_.col(k) + s * c_.col(k + 1);
    if (u_dot) *u_dot = (c_.col(k + 1) - c_.col(k)) / h_;
  }

 private:
  double t0_, h_;
  Eigen::MatrixXd c_;
};

// g = (|u|^2 + w |lambda|^2) / 2 divided by a scale S ~ J, with lambda from ocp::'s sparse
// augmented system at (q, v, u) (as ocp::OcpObjective integrates it) or IDAS's lambda
// (--quadrature idas).
class RunningCost : public dae::QuadratureIntegrand {
 public:
  // kind: "augmented" (ocp::AugmentedSystem), "dae-augmented" (dae::AugmentedSolver), "idas".
  RunningCost(const dae::DescriptorModel& model, double lambda_weight, const std::string& kind)
      : augmented_system_(model), solver_(model), w_(lambda_weight), kind_(kind) {}
  int size() const override { return 1; }
  void Eval(double, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
            const Eigen::VectorXd& lambda, const Eigen::VectorXd& u,
            Eigen::VectorXd* out) const override {
    out->resize(1);
    const Eigen::VectorXd* l = &lambda;
    if (kind_ == "augmented") {
      augmented_system_.Solve(q, v, u, &lambda_, nullptr);
      l = &lambda_;
    } else if (kind_ == "dae-augmented") {
      solver_.Solve(q, v, u, &lambda_, nullptr);
      l = &lambda_;
    }
    (*out)[0] = 0.5 * (u.squaredNorm() + w_ * l->squaredNorm()) / scale;
  }
  double scale = 1.0;

 private:
  mutable ocp::AugmentedSystem augmented_system_;
  mutable dae::AugmentedSolver solver_;
  mutable Eigen::VectorXd lambda_;
  double w_;
  std::string kind_;
};

struct Case {
  std::string name;
  dae::DescriptorModel model;
  double lambda_weight;
  std::vector<int> held_q, held_v;  // the thetas and omegas, as the problem files hold them
};

Case MakeCase(const std::string& name) {
  Case c;
  c.name = name;
  if (name == "pd-2b") {
    c.model = dae::MakePendulum(10, 1, -0.5236, 1);
    c.lambda_weight = 1.0;
  } else if (name == "mp-3b") {
    c.model = dae::MakeTwoLinkArm(1, 0.5, 1, 0.5, -M_PI / 3, -M_PI / 6);
    c.lambda_weight = 0.1;
  } else if (name.rfind("ch-", 0) == 0) {
    c.model = dae::MakeChain(std::atoi(name.c_str() + 3));
    c.lambda_weight = 0.01;
  } else {
    std::fprintf(stderr, "unknown case %s\n", name.c_str());
    std::exit(2);
  }
  for (int b = 0; b < c.model.num_bodies(); ++b) {
    c.held_q.push_back(3 * b + 2);
    c.held_v.push_back(3 * b + 2);
  }
  return c;
}

// Node values: zero (the files' initial guess) or a swing u_j(t) = A sin(2 pi t + j) whose slope
// jumps at every node.
Eigen::MatrixXd NodeValues(const std::string& control, int nu, int intervals) {
  Eigen::MatrixXd c = Eigen::MatrixXd::Zero(nu, intervals + 1);
  if (control == "swing") {
    const double amplitude = nu == 1 ? 20.0 : 2.0;
    for (int k = 0; k <= intervals; ++k)
      for (int j = 0; j < nu; ++j)
        c(j, k) = amplitude * std::sin(2 * M_PI * k / intervals + j);
  }
  return c;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> names;
  std::string control = "swing";
  int intervals = 100, repeat = 5;
  dae::IntegratorOptions options;  // defaults: GGL, rtol 1e-9, atol 1e-11
  bool record = false;
  std::string quadrature = "augmented";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "%s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--case") names.push_back(next());
    else if (a == "--control") control = next();
    else if (a == "--intervals") intervals = std::atoi(next().c_str());
    else if (a == "--repeat") repeat = std::atoi(next().c_str());
    else if (a == "--rtol") options.rtol = std::atof(next().c_str());
    else if (a == "--atol") options.atol = std::atof(next().c_str());
    else if (a == "--merge") options.restart_at_continuous_breakpoints = false;
    else if (a == "--restart") options.restart_at_continuous_breakpoints = true;
    else if (a == "--record") record = true;
    else if (a == "--quadrature-across-segments") options.quadrature_across_segments = true;
    else if (a == "--quadrature") quadrature = next();
    else if (a == "--max-order") options.max_order = std::atoi(next().c_str());
    else if (a == "--no-step-scaling") options.scale_weights_by_step = false;
    else if (a == "--multiplier-atol-factor") options.multiplier_atol_factor = std::stod(next());
    else if (a == "--velocity-atol-factor") options.velocity_atol_factor = std::stod(next());
    else if (a == "--formulation") dae::ParseFormulation(next(), &options.formulation);
    else {
      std::fprintf(stderr, "unknown argument %s\n", a.c_str());
      return 2;
    }
  }
  if (names.empty()) names = {"pd-2b", "mp-3b", "ch-2", "ch-4", "ch-8", "ch-16", "ch-32", "ch-64"};

  std::printf("| case | control | segments | ms per solve | steps | residuals | Jacobians | "
              "Newton iters | conv fails | err fails | J running |\n"
              "|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const std::string& name : names) {
    Case c = MakeCase(name);
    PiecewiseLinear u(0.0, 1.0, NodeValues(control, c.model.nu(), intervals));
    RunningCost cost(c.model, c.lambda_weight, quadrature);
    std::vector<double> ts;
    for (int k = 0; k <= intervals; ++k) ts.push_back(static_cast<double>(k) / intervals);
    Eigen::VectorXd u0;
    u.Eval(0.0, 0, &u0, nullptr);
    double best = 1e300;
    dae::Trajectory tr;
    dae::IntegrationResult result;
    int segments = 0;
    for (int r = 0; r < repeat; ++r) {
      const auto start = std::chrono::steady_clock::now();
      dae::ForwardIntegrator integrator(c.model, options);
      const auto x0 = integrator.MakeConsistent(0.0, c.model.InitialPositions(),
                                                c.model.InitialVelocities(), u, c.held_q, c.held_v);
      Eigen::VectorXd g0;
      cost.scale = 1.0;
      cost.Eval(0.0, x0.q, x0.v, x0.lambda, u0, &g0);
      cost.scale = std::max(1.0, std::abs(g0[0]));
      result = integrator.Solve(x0, 1.0, u, ts, quadrature == "none" ? nullptr : &cost, &tr,
                                record);
      const double ms =
          1e3 * std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      best = std::min(best, ms);
      segments = integrator.num_segments();
    }
    if (result.status != dae::IntegrationStatus::kSuccess) {
      std::printf("| %s | %s | %d | failed: %s | | | | | | | |\n", name.c_str(), control.c_str(),
                  segments, result.message.c_str());
      continue;
    }
    const auto& s = tr.stats;
    std::printf("| %s | %s | %d | %.2f | %ld | %ld | %ld | %ld | %ld | %ld | %.10g |\n",
                name.c_str(), control.c_str(), segments, best, s.steps, s.residual_evals,
                s.jacobian_evals, s.nonlinear_iters, s.nonlinear_conv_fails, s.error_test_fails,
                tr.quadratures.empty() ? 0.0 : cost.scale * tr.quadratures[0]);
    std::fflush(stdout);
  }
  return 0;
}
