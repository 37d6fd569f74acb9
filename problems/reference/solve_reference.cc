#include "problems/reference/solve_reference.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>

#include "common/input_error.h"

namespace problems {
namespace {

// Shooting nodes of the free motion (u = 0) with zero costate.
Eigen::MatrixXd FreeMotionNodes(const MinimalModel& model, const Eigen::VectorXd& x0, double tf,
                                int intervals, const PontryaginIntegratorOptions& opt) {
  std::vector<double> times;
  for (int k = 0; k < intervals; ++k) times.push_back(tf * k / intervals);
  const MinimalSolution free = SimulateMinimal(
      model, [&](double) { return Eigen::VectorXd::Zero(model.nu()); }, x0, times, opt.rtol,
      opt.atol);
  const int nx = model.nx();
  Eigen::MatrixXd nodes = Eigen::MatrixXd::Zero(2 * nx, intervals);
  for (int k = 0; k < intervals; ++k)
    nodes.col(k).head(nx) = free.ok ? Eigen::VectorXd(free.x.col(k)) : x0;
  return nodes;
}

// Shooting nodes on the straight line from x0 to the target at rest, with zero costate.
Eigen::MatrixXd StraightLineNodes(const ReferenceProblem& problem, int nx, int intervals) {
  const int n = nx / 2;
  Eigen::MatrixXd nodes = Eigen::MatrixXd::Zero(2 * nx, intervals);
  if (problem.theta_target.size() != n) {
    throw common::InputError("ReferenceProblem " + problem.id,
                          "a straight-line initial guess needs theta_target");
  }
  const Eigen::VectorXd c0 = problem.x0.head(n);
  const Eigen::VectorXd slope = (problem.theta_target - c0) / problem.tf;
  for (int k = 0; k < intervals; ++k) {
    const double t = problem.tf * k / intervals;
    nodes.col(k).head(n) = c0 + t * slope;
    nodes.col(k).segment(n, n) = slope;
  }
  nodes.col(0).head(nx) = problem.x0;
  return nodes;
}

void CheckOptions(const ReferenceOptions& o) {
  const ShootingOptions& s = o.shooting;
  if (s.intervals < 1) throw common::InputError("ReferenceOptions.shooting.intervals", "must be >= 1");
  if (!(s.residual_tol > 0.0))
    throw common::InputError("ReferenceOptions.shooting.residual_tol", "must be positive");
  if (!(s.integrator.rtol > 0.0) || !(s.integrator.atol > 0.0))
    throw common::InputError("ReferenceOptions.shooting.integrator", "rtol and atol must be positive");
  double last = 0.0;
  for (double f : o.continuation) {
    if (!(f > last) || f > 1.0)
      throw common::InputError("ReferenceOptions.continuation", "scales must increase within (0, 1]");
    last = f;
  }
  if (!o.continuation.empty() && last != 1.0)
    throw common::InputError("ReferenceOptions.continuation", "the last scale must be 1");
  for (size_t k = 1; k < o.output_times.size(); ++k)
    if (!(o.output_times[k] >= o.output_times[k - 1]))
      throw common::InputError("ReferenceOptions.output_times", "must be nondecreasing");
}

}  // namespace

std::string ReferenceSolution::BriefReport() const {
  char buf[512];
  std::snprintf(buf, sizeof(buf),
                "%s: J = %.12g (running %.12g, terminal %.12g), residual %.2e (abs %.2e), "
                "%d Newton iterations, %d continuation steps, %ld CVODES steps, %.3f s",
                status == ReferenceStatus::kConverged ? "converged" : message.c_str(), J,
                J_running, J_terminal, residual, residual_abs, newton_iterations,
                continuation_steps, integrator.steps, wall_seconds);
  return buf;
}

ReferenceSolution SolveReference(const ReferenceProblem& problem, const ReferenceOptions& options) {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  CheckOptions(options);
  const std::unique_ptr<MinimalModel> model = problem.MakeModel();
  problem.MakeCost(*model);  // validates the data before any work
  const int nx = model->nx(), nu = model->nu();
  const double tf = problem.tf;
  const int intervals = options.shooting.intervals;

  const bool has_terminal = problem.family != ProblemFamily::kSlidingMasses &&
                            (problem.alpha > 0.0 || problem.beta > 0.0);
  const bool warm = options.initial_nodes.size() > 0;
  if (warm && (options.initial_nodes.rows() != 2 * nx || options.initial_nodes.cols() != intervals))
    throw common::InputError("ReferenceOptions.initial_nodes",
                          "must be 2 nx x shooting.intervals (" + std::to_string(2 * nx) + " x " +
                              std::to_string(intervals) + ")");
  std::vector<double> ladder = options.continuation;
  if (ladder.empty())
    ladder = has_terminal && !warm ? std::vector<double>{0.1, 0.3, 0.6, 1.0}
                                   : std::vector<double>{1.0};

  ReferenceSolution sol;
  InitialGuess guess = options.initial_guess;
  if (guess == InitialGuess::kAuto)
    guess = has_terminal ? InitialGuess::kStraightLine : InitialGuess::kFreeMotion;
  Eigen::MatrixXd nodes =
      warm ? options.initial_nodes
           : guess == InitialGuess::kStraightLine
                 ? StraightLineNodes(problem, nx, intervals)
                 : FreeMotionNodes(*model, problem.x0, tf, intervals, options.shooting.integrator);
  std::unique_ptr<PontryaginSystem> system;
  std::unique_ptr<PontryaginIntegrator> integrator;
  PontryaginIntegratorStats stats;
  auto collect = [&]() {
    if (!integrator) return;
    const PontryaginIntegratorStats& s = integrator->stats();
    stats.integrations += s.integrations;
    stats.steps += s.steps;
    stats.rhs_evals += s.rhs_evals;
    stats.jacobian_evals += s.jacobian_evals;
  };
  auto solve_at = [&](double scale, ShootingResult* res) {
    collect();
    integrator.reset();
    system = MakePontryaginSystem(
        *model, problem.MakeCost(*model, scale, options.continue_lambda_weight ? scale : 1.0));
    // Intermediate extremals are only guesses for the next step: solve them loosely.
    ShootingOptions shooting = options.shooting;
    shooting.verbose = shooting.verbose || options.verbose;
    if (scale < 1.0) {
      shooting.residual_tol = std::max(shooting.residual_tol, options.intermediate_residual_tol);
      shooting.integrator.rtol = std::max(shooting.integrator.rtol, options.intermediate_rtol);
      shooting.integrator.atol = std::max(shooting.integrator.atol, options.intermediate_rtol);
    }
    integrator = std::make_unique<PontryaginIntegrator>(*system, shooting.integrator);
    if (options.verbose) std::printf(" continuation scale %.6g\n", scale);
    *res = SolveMultipleShooting(*system, integrator.get(), problem.x0, tf, nodes, shooting);
    sol.newton_iterations += res->iterations;
    return res->converged;
  };

  ShootingResult res;
  // With the lambda weight scaled too, scale 0 leaves the cost int |u|^2 (extremal: the free
  // motion), so a failed first rung may retry closer to it; otherwise the first rung must succeed.
  double last_ok = options.continue_lambda_weight ? 0.0 : -1.0;
  bool ok = true;
  size_t next = 0;
  int refinements = 0;
  while (next < ladder.size()) {
    double target = ladder[next];
    if (solve_at(target, &res)) {
      nodes = res.nodes;
      last_ok = target;
      sol.continuation_scales.push_back(target);
      ++sol.continuation_steps;
      ++next;
      continue;
    }
    // Retry with a smaller increment from the last converged extremal.
    if (last_ok < 0.0 || refinements >= options.max_continuation_refinements) {
      ok = false;
      break;
    }
    ++refinements;
    const double mid = last_ok > 0.0 ? std::sqrt(last_ok * target) : 0.1 * target;
    ladder.insert(ladder.begin() + next, mid);
  }
  sol.message = res.message;
  sol.residual = res.residual;
  sol.residual_abs = res.residual_abs;
  // On failure report the last Newton iterate of the failed solve (with its cost), not a mix.
  if (!ok) nodes = res.nodes;
  sol.nodes = nodes;
  sol.status = ok ? ReferenceStatus::kConverged : ReferenceStatus::kNotConverged;
  if (!ok && options.verbose) std::printf(" reference solve failed: %s\n", res.message.c_str());

  // Output on the user grid, each point integrated from the node of its interval.
  sol.t = options.output_times;
  if (sol.t.empty())
    for (int k = 0; k <= 100; ++k) sol.t.push_back(tf * k / 100.0);
  const Eigen::Index nt = static_cast<Eigen::Index>(sol.t.size());
  Eigen::MatrixXd y(2 * nx, nt);
  double running = 0.0;
  Eigen::VectorXd y_end;
  for (int k = 0; k < intervals; ++k) {
    const double t0 = tf * k / intervals, t1 = tf * (k + 1) / intervals;
    std::vector<double> ts;
    std::vector<Eigen::Index> cols;
    for (Eigen::Index j = 0; j < nt; ++j) {
      const double tj = sol.t[j];
      const bool in = (tj >= t0 && tj < t1) || (k == intervals - 1 && tj >= t1) ||
                      (k == 0 && tj < t0);
      if (in) {
        ts.push_back(std::min(std::max(tj, t0), t1));
        cols.push_back(j);
      }
    }
    Eigen::MatrixXd samples;
    double quad = 0.0;
    if (!integrator->Integrate(t0, t1, nodes.col(k), &y_end, nullptr, &quad, &ts, &samples)) {
      sol.status = ReferenceStatus::kNotConverged;
      sol.message = "integration failed while sampling the solution";
      break;
    }
    running += quad;
    for (size_t c = 0; c < cols.size(); ++c) y.col(cols[c]) = samples.col(c);
  }
  collect();
  integrator.reset();

  sol.J_running = running;
  sol.J_terminal = system->Terminal(y_end.head(nx), nullptr, nullptr);
  sol.J = sol.J_running + sol.J_terminal;
  sol.x = y.topRows(nx);
  sol.p = y.bottomRows(nx);
  sol.u.resize(nu, nt);
  sol.q.resize(model->nq(), nt);
  sol.v.resize(model->nq(), nt);
  sol.lambda.resize(model->nlambda(), nt);
  for (Eigen::Index j = 0; j < nt; ++j) {
    const Eigen::VectorXd yj = y.col(j);
    const Eigen::VectorXd xj = yj.head(nx);
    sol.u.col(j) = system->Control(yj.data());
    sol.q.col(j) = model->DescriptorPositions(xj);
    sol.v.col(j) = model->DescriptorVelocities(xj);
    sol.lambda.col(j) = model->ReactionForces(sol.t[j], xj, sol.u.col(j));
  }
  sol.integrator = stats;
  sol.wall_seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return sol;
}

}  // namespace problems
