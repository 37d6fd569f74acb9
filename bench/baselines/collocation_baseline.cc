// collocation_baseline: solves catalogue problems by Hermite-Simpson collocation + IPOPT and
// prints J, its error to J*, IPOPT iterations and the median solve time; with --u, u(t) too.
// Exit status 1 if any solve did not converge (or, with --self-check, a check failed).
#include <IpoptConfig.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>

#include "bench/baselines/collocation.h"
#include "bench/baselines/self_check.h"

int main(int argc, char** argv) {
  CLI::App cli("Direct-collocation (Hermite-Simpson, piecewise-constant u) + IPOPT baseline");
  std::vector<std::string> ids = {"pd-2b", "mp-3b"};
  std::vector<int> grids = {50, 100, 200};
  int repetitions = 7;
  bool print_u = false;
  baselines::CollocationOptions options;
  cli.add_option("-p,--problem", ids, "problem ids (pd-2b, mp-3b)");
  cli.add_option("-N,--intervals", grids, "numbers of control intervals");
  cli.add_option("-r,--repetitions", repetitions, "timed solves after one warm-up (median)");
  cli.add_flag("--u", print_u, "print u(t) on the grid after each solve");
  cli.add_option("--tol", options.tol, "IPOPT tol");
  cli.add_option("--mu-strategy", options.mu_strategy, "IPOPT mu_strategy");
  cli.add_option("--max-gradient", options.nlp_scaling_max_gradient,
                 "IPOPT nlp_scaling_max_gradient");
  cli.add_option("--print-level", options.print_level, "IPOPT print_level");
  cli.add_option("--derivative-test", options.derivative_test,
                 "IPOPT derivative_test (none, first-order, second-order)");
  cli.add_option("--ipopt-options", options.options_file,
                 "IPOPT options file applied after the defaults (for tuning)");
  bool self_check = false;
  cli.add_flag("--self-check", self_check,
               "check the models against the descriptor equations and the NLP derivatives "
               "against central differences (N = 6), then exit");
  CLI11_PARSE(cli, argc, argv);

  if (self_check) {
    bool passed = true;
    for (const std::string& id : ids) {
      const baselines::SelfCheckResult c = baselines::SelfCheck(id, 6);
      std::printf("%-6s descriptor residual %.2e  gradient %.2e  jacobian %.2e  hessian %.2e  %s\n",
                  id.c_str(), c.descriptor_residual, c.gradient_error, c.jacobian_error,
                  c.hessian_error, c.passed ? "passed" : "FAILED");
      passed = passed && c.passed;
    }
    return passed ? 0 : 1;
  }

  std::printf("# Hermite-Simpson collocation, piecewise-constant u, IPOPT %s (%s, tol %g, "
              "mu_strategy %s, nlp_scaling_max_gradient %g), exact Jacobian and Hessian; "
              "%u hardware threads\n",
              IPOPT_VERSION, options.linear_solver.c_str(), options.tol,
              options.mu_strategy.c_str(), options.nlp_scaling_max_gradient,
              std::thread::hardware_concurrency());
  std::printf("# J: NLP objective; J_sim: the same u re-simulated (RK4, 64 steps/interval); "
              "time, cpu: median wall and process CPU time of %d solves after a warm-up\n", repetitions);
  std::printf("%-6s %5s %5s %16s %10s %16s %10s %10s %10s %10s  %s\n", "id", "N", "iter", "J",
              "rel_err", "J_sim", "rel_sim", "time_ms", "min_ms", "cpu_ms", "status");
  bool all_converged = true;
  try {
    for (const std::string& id : ids) {
      for (int N : grids) {
        const baselines::BaselineResult r =
            baselines::SolveCollocation(id, N, repetitions, options);
        all_converged = all_converged && r.converged;
        const double j_sim = r.u.empty() ? NAN : baselines::SimulatedCost(id, r.u, N);
        double min_s = r.all_seconds.empty() ? NAN : r.all_seconds[0];
        for (double s : r.all_seconds) min_s = std::fmin(min_s, s);
        std::printf("%-6s %5d %5d %16.9f %10.3e %16.9f %10.3e %10.2f %10.2f %10.2f  %s\n",
                    id.c_str(), N, r.iterations, r.J, (r.J - r.J_reference) / r.J_reference,
                    j_sim, (j_sim - r.J_reference) / r.J_reference, 1e3 * r.seconds,
                    1e3 * min_s, 1e3 * r.cpu_seconds, r.status.c_str());
        if (print_u) {
          std::printf("# u(t) of %s, N = %d: t_k t_k+1 u_k...\n", id.c_str(), N);
          for (int k = 0; k < N; ++k) {
            std::printf("%.6f %.6f", r.t[k], r.t[k + 1]);
            for (int j = 0; j < r.nu; ++j) std::printf(" %.8f", r.u[k * r.nu + j]);
            std::printf("\n");
          }
        }
        std::fflush(stdout);
      }
    }
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "collocation_baseline: %s\n", e.what());
    return 2;
  }
  return all_converged ? 0 : 1;
}
