// Cost of one objective evaluation with gradient as ocp::Solve runs it (OcpObjective::Evaluate:
// forward solve with the running-cost quadrature, backward adjoint solve, gradient quadrature)
// on PD-2b and MP-3b, PWL (or --kind) on 100 intervals (or --intervals), the problem files' tolerances (GGL, rtol 1e-9,
// atol 1e-11) unless changed. Prints wall time per evaluation (best of --repeat), forward and
// backward steps, J and |dJ/dc|.
//
//   gradient_cost [--case pd-2b|mp-3b] [--control zero|swing|FILE] [--repeat R] [--rtol X]
//                 [--atol X] [--merge] [--solve-to FILE] [--checkpoint-steps K]
//                 [--gradient-to FILE] [--no-gradient] [--kind pwc|pwl|spline] [--intervals N]
// --control FILE reads the coefficients (one per line, as written by --solve-to). --solve-to
// first solves the problem with ocp::Solve (L-BFGS, gradient tolerance 1e-8) and writes c* there.
// Under callgrind (--collect-atstart=no) only the last evaluation is counted: use --repeat 2
// for the steady state (the first evaluation also creates the IDAS memories).
#include <chrono>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include <valgrind/callgrind.h>

#include "testing/catalogue_problems.h"
#include "ocp/objective/ocp_objective.h"
#include "ocp/solve.h"

namespace {

Eigen::VectorXd ReadVector(const std::string& path) {
  std::ifstream in(path);
  std::vector<double> v;
  double x;
  while (in >> x) v.push_back(x);
  return Eigen::Map<Eigen::VectorXd>(v.data(), v.size());
}

void WriteVector(const std::string& path, const Eigen::VectorXd& c) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  for (int i = 0; i < c.size(); ++i) std::fprintf(f, "%.17g\n", c[i]);
  std::fclose(f);
}

}  // namespace

int main(int argc, char** argv) {
  std::string name = "pd-2b", control = "swing", solve_to, gradient_to;
  int repeat = 5;
  bool with_gradient = true;  // --no-gradient: J only (the forward solve with its quadrature)
  ocp::ControlKind kind = ocp::ControlKind::kPiecewiseLinear;
  int intervals = 100;
  dae::IntegratorOptions options;
  options.rtol = 1e-9;
  options.atol = 1e-11;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "%s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--case") name = next();
    else if (a == "--control") control = next();
    else if (a == "--repeat") repeat = std::atoi(next().c_str());
    else if (a == "--rtol") options.rtol = std::atof(next().c_str());
    else if (a == "--atol") options.atol = std::atof(next().c_str());
    else if (a == "--merge") options.restart_at_continuous_breakpoints = false;
    else if (a == "--restart") options.restart_at_continuous_breakpoints = true;
    else if (a == "--checkpoint-steps") options.checkpoint_steps = std::atoi(next().c_str());
    else if (a == "--solve-to") solve_to = next();
    else if (a == "--gradient-to") gradient_to = next();
    else if (a == "--no-gradient") with_gradient = false;
    else if (a == "--intervals") intervals = std::atoi(next().c_str());
    else if (a == "--kind") {
      const std::string k = next();
      if (!ocp::ParseControlKind(k, &kind)) {
        std::fprintf(stderr, "unknown control kind %s\n", k.c_str());
        return 2;
      }
    }
    else {
      std::fprintf(stderr, "unknown option %s\n", a.c_str());
      return 2;
    }
  }
  std::string id = name;  // pd-2b -> PD-2b
  for (char& ch : id)
    if (std::isalpha(static_cast<unsigned char>(ch)) && &ch < &id[id.find('-')])
      ch = static_cast<char>(std::toupper(ch));
  const ocp::Problem problem = ocp::MakeCatalogueProblem(id, kind, intervals);

  if (!solve_to.empty()) {
    ocp::SolverOptions so;
    so.method = ocp::Method::kLbfgs;
    so.integrator = options;
    so.gradient_tolerance = 1e-8;
    ocp::SolverSummary summary;
    ocp::Solution solution;
    ocp::Solve(so, problem, &summary, &solution);
    std::printf("%s solved: J = %.12g, %s\n", id.c_str(), solution.cost,
                summary.BriefReport().c_str());
    WriteVector(solve_to, solution.coefficients);
    return solution.ok ? 0 : 1;
  }

  ocp::OcpObjective objective(problem, options);
  const ocp::ControlParameterization& p = objective.parameterization();
  Eigen::VectorXd c = Eigen::VectorXd::Zero(p.num_parameters());
  if (control == "swing") {
    for (int k = 0; k < p.num_basis(); ++k)
      for (int j = 0; j < p.nu(); ++j) {
        const double t = problem.t0 + (problem.tf - problem.t0) * k / (p.num_basis() - 1);
        c[p.index(k, j)] = 5.0 * std::sin(2.0 * M_PI * t + j);
      }
  } else if (control != "zero") {
    c = ReadVector(control);
    if (c.size() != p.num_parameters()) {
      std::fprintf(stderr, "%s: %d values, expected %d\n", control.c_str(),
                   static_cast<int>(c.size()), p.num_parameters());
      return 2;
    }
  }
  double best = INFINITY, cost = 0.0;
  Eigen::VectorXd g;
  std::string error;
  dae::IntegratorStats fs, bs;
  for (int r = 0; r < repeat; ++r) {
    const dae::IntegratorStats f0 = objective.forward_stats(), b0 = objective.backward_stats();
    const bool measured = r == repeat - 1;
    if (measured) CALLGRIND_TOGGLE_COLLECT;
    const auto start = std::chrono::steady_clock::now();
    const bool ok = objective.Evaluate(c, &cost, with_gradient ? &g : nullptr, &error);
    if (measured) CALLGRIND_TOGGLE_COLLECT;
    if (!ok) {
      std::fprintf(stderr, "evaluation failed: %s\n", error.c_str());
      return 1;
    }
    const double s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    best = std::min(best, s);
    fs.steps = objective.forward_stats().steps - f0.steps;
    bs.steps = objective.backward_stats().steps - b0.steps;
    fs.residual_evals = objective.forward_stats().residual_evals - f0.residual_evals;
    bs.residual_evals = objective.backward_stats().residual_evals - b0.residual_evals;
  }
  const double j_star = ocp::CatalogueReferenceCost(id);
  std::printf("%s %s rtol %.0e %s: J = %.15g ((J - J*)/J* = %.2e) |g| = %.10g, %.2f ms per "
              "gradient, forward %ld steps / %ld res, backward %ld steps / %ld res\n",
              id.c_str(), control.c_str(), options.rtol,
              options.restart_at_continuous_breakpoints ? "restart" : "merged", cost,
              (cost - j_star) / j_star, g.norm(), 1e3 * best, fs.steps, fs.residual_evals,
              bs.steps, bs.residual_evals);
  if (!gradient_to.empty()) WriteVector(gradient_to, g);
  return 0;
}
