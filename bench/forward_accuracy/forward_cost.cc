// Cost of one forward simulation as ocp::Solve runs it: the catalogue problems (PD-2b, MP-3b,
// CH-N of testing/catalogue_problems.h), a piecewise-linear control on a uniform grid, J by the
// one rule of ocp/objective/cost_evaluation.h (the running cost as an error-controlled
// quadrature), the problem files' tolerances (GGL, rtol 1e-9, atol 1e-11).
// Prints wall time per solve (best of several), steps, residual and Jacobian evaluations.
//
//   forward_cost [--case NAME] [--control zero|swing] [--intervals N] [--repeat R]
//                [--rtol X] [--atol X] [--merge] [--record] [--quadrature cost|none]
//                [--max-order K] [--no-step-scaling] [--multiplier-atol-factor X]
//                [--velocity-atol-factor X] [--formulation ggl|index3]
//                [--quadrature-across-segments]
// NAME: pd-2b, mp-3b, ch-N (default: all of pd-2b mp-3b ch-2 .. ch-64). --merge integrates
// across the continuous breakpoints of the control (restart_at_continuous_breakpoints = false).
// --quadrature none: the integrator alone, without the cost. Under callgrind use --repeat 1.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "dae/forward_integrator.h"
#include "ocp/objective/cost_evaluation.h"
#include "testing/catalogue_problems.h"

namespace {

std::string CatalogueId(const std::string& name) {
  if (name == "pd-2b") return "PD-2b";
  if (name == "mp-3b") return "MP-3b";
  if (name.rfind("ch-", 0) == 0) return "CH-" + name.substr(3);
  std::fprintf(stderr, "unknown case %s\n", name.c_str());
  std::exit(2);
}

// Node values (the coefficients of the piecewise-linear control): zero (the files' initial
// guess) or a swing u_j(t) = A sin(2 pi t + j) whose slope jumps at every node.
Eigen::VectorXd NodeValues(const std::string& control, int nu, int intervals) {
  Eigen::VectorXd c = Eigen::VectorXd::Zero(nu * (intervals + 1));
  if (control == "swing") {
    const double amplitude = nu == 1 ? 20.0 : 2.0;
    for (int k = 0; k <= intervals; ++k)
      for (int j = 0; j < nu; ++j)
        c[k * nu + j] = amplitude * std::sin(2 * M_PI * k / intervals + j);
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
  std::string quadrature = "cost";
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
  if (quadrature != "cost" && quadrature != "none") {
    std::fprintf(stderr, "--quadrature: cost or none, got %s\n", quadrature.c_str());
    return 2;
  }
  if (names.empty()) names = {"pd-2b", "mp-3b", "ch-2", "ch-4", "ch-8", "ch-16", "ch-32", "ch-64"};

  std::printf("| case | control | segments | ms per solve | steps | residuals | Jacobians | "
              "Newton iters | conv fails | err fails | J running |\n"
              "|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const std::string& name : names) {
    const ocp::Problem problem =
        ocp::MakeCatalogueProblem(CatalogueId(name), ocp::ControlKind::kPiecewiseLinear, intervals);
    const ocp::ControlParameterization parameterization = problem.MakeParameterization();
    const ocp::ParameterizedControl u(parameterization,
                                      NodeValues(control, problem.model->nu(), intervals));
    const ocp::CostFunctional cost = problem.MakeCost();
    const std::vector<double> ts = parameterization.nodes();
    double best = 1e300;
    dae::Trajectory tr;
    std::string failure;
    double running = 0.0;
    int segments = 0;
    for (int r = 0; r < repeat; ++r) {
      const auto start = std::chrono::steady_clock::now();
      dae::ForwardIntegrator integrator(*problem.model, options);
      if (quadrature == "none") {
        const auto x0 = integrator.MakeConsistent(problem.t0, problem.InitialPositions(),
                                                  problem.InitialVelocities(), u, problem.held_q,
                                                  problem.held_v);
        const dae::IntegrationResult result =
            integrator.Solve(x0, problem.tf, u, ts, nullptr, &tr, record);
        failure = result.status == dae::IntegrationStatus::kSuccess ? "" : result.message;
      } else {
        ocp::CostEvaluator evaluator(problem, cost, &integrator);
        const ocp::CostEvaluation e = evaluator.Evaluate(u, ts, &tr, record);
        failure = e.ok ? "" : e.message;
        running = e.running_cost;
      }
      const double ms =
          1e3 * std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      best = std::min(best, ms);
      segments = integrator.num_segments();
    }
    if (!failure.empty()) {
      std::printf("| %s | %s | %d | failed: %s | | | | | | | |\n", name.c_str(), control.c_str(),
                  segments, failure.c_str());
      continue;
    }
    const auto& s = tr.stats;
    std::printf("| %s | %s | %d | %.2f | %ld | %ld | %ld | %ld | %ld | %ld | %.10g |\n",
                name.c_str(), control.c_str(), segments, best, s.steps, s.residual_evals,
                s.jacobian_evals, s.nonlinear_iters, s.nonlinear_conv_fails, s.error_test_fails,
                running);
    std::fflush(stdout);
  }
  return 0;
}
