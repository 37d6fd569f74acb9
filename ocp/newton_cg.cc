#include "ocp/newton_cg.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "ocp/box_line_search.h"
#include "ocp/minimizer_monitor.h"

namespace ocp {

namespace {

// H v at c by the objective, or by differences of gradients along v.
class HessianVectorProduct {
 public:
  explicit HessianVectorProduct(MinimizerMonitor* monitor) : monitor_(monitor) {}
  // True while the objective's own product is in use (no differencing error).
  bool exact() const { return use_objective_; }

  // g = dJ/dc at c (already known). False when no product could be formed.
  bool Apply(const Eigen::VectorXd& c, const Eigen::VectorXd& g, const Eigen::VectorXd& v,
             Eigen::VectorXd* Hv) {
    if (use_objective_) {
      if (monitor_->ObjectiveHessianVectorProduct(c, v, Hv)) return true;
      use_objective_ = false;  // not offered (or failed): differences from now on
    }
    const SolverOptions& options = monitor_->options();
    const double v_norm = v.lpNorm<Eigen::Infinity>();
    if (!(v_norm > 0.0)) {
      *Hv = Eigen::VectorXd::Zero(v.size());
      return true;
    }
    const double h = options.newton_cg_difference_step *
                     std::max(1.0, c.lpNorm<Eigen::Infinity>()) / v_norm;
    // The difference points may leave the box by h v: J is smooth across the bounds (they are
    // limits on the control, not on where the model is defined), and projecting them would
    // difference a different function. A failed evaluation tries the other side.
    double cost = 0.0;
    std::string error;
    Eigen::VectorXd g_plus, g_minus;
    ++monitor_->summary()->num_hessian_vector_products;
    const bool plus_ok = monitor_->Evaluate(c + h * v, &cost, &g_plus, &error);
    if (plus_ok && options.newton_cg_central_differences &&
        monitor_->Evaluate(c - h * v, &cost, &g_minus, &error)) {
      *Hv = (g_plus - g_minus) / (2.0 * h);
      return true;
    }
    if (plus_ok) {
      *Hv = (g_plus - g) / h;
      return true;
    }
    if (!monitor_->EvaluationsLeft() || !monitor_->Evaluate(c - h * v, &cost, &g_minus, &error))
      return false;
    *Hv = (g - g_minus) / h;
    return true;
  }

 private:
  MinimizerMonitor* monitor_;
  bool use_objective_ = true;
};

}  // namespace

void MinimizeNewtonCg(const SolverOptions& options, Objective* objective, Eigen::VectorXd* c,
                      SolverSummary* summary) {
  MinimizerMonitor monitor(options, objective, c, summary);
  const BoxConstraints& box = monitor.box();
  Eigen::VectorXd x = *c, g;
  double f = 0.0;
  std::string error;
  if (!monitor.Evaluate(x, &f, &g, &error)) {
    monitor.Finish(TerminationType::kEvaluationFailure, "initial point: " + error);
    return;
  }
  double gradient_norm = monitor.StationarityNorm(x, g);
  const double initial_gradient_norm = gradient_norm;
  IterationRecord initial;
  initial.cost = f;
  initial.gradient_norm = gradient_norm;
  monitor.Record(initial);

  HessianVectorProduct hessian(&monitor);
  while (!monitor.StopBeforeIteration(f, gradient_norm)) {
    const Eigen::VectorXd mask = box.EpsilonFreeMask(x, g, objective->ApplyInverseGram(g));
    // Preconditioner (G^-1)_FF: G^-1 restricted to the free subspace.
    auto precondition = [&](const Eigen::VectorXd& v) {
      return Eigen::VectorXd(objective->ApplyInverseGram(v.cwiseProduct(mask)).cwiseProduct(mask));
    };

    Eigen::VectorXd r = -g.cwiseProduct(mask);
    Eigen::VectorXd z = precondition(r);
    const Eigen::VectorXd steepest = z;  // -G^-1 g on F
    double rz = r.dot(z);
    const double residual0 = std::sqrt(std::max(0.0, rz));
    // CG stops at eta times the initial residual, and never below what convergence needs.
    // Differenced products are accurate to ~ h (truncation) and ~ noise / h (the noise of
    // the gradients): a residual reduction beyond that is noise.
    double eta = std::min(options.newton_cg_max_forcing,
                          initial_gradient_norm > 0.0 ? gradient_norm / initial_gradient_norm
                                                      : 1.0);
    if (!hessian.exact()) {
      const double h = options.newton_cg_difference_step;
      eta = std::max(eta, std::min(options.newton_cg_max_forcing,
                                   std::max(10.0 * h, options.line_search_cost_noise / h)));
    }
    const double residual_floor =
        0.5 * options.gradient_tolerance * std::max(1.0, std::abs(f));
    Eigen::VectorXd p = Eigen::VectorXd::Zero(x.size()), direction = z, Hd;
    int cg_iterations = 0;
    for (int j = 0; j < options.newton_cg_max_cg_iterations; ++j) {
      // Keep one evaluation for the line search.
      if (monitor.summary()->num_evaluations + 2 > options.max_evaluations) break;
      if (!hessian.Apply(x, g, direction, &Hd)) break;
      ++cg_iterations;
      Hd = Hd.cwiseProduct(mask);
      const double curvature = direction.dot(Hd);
      if (!(curvature > 0.0)) break;  // negative curvature: keep p (or steepest descent)
      const double a = rz / curvature;
      p += a * direction;
      r -= a * Hd;
      z = precondition(r);
      const double rz_next = r.dot(z);
      const double residual = std::sqrt(std::max(0.0, rz_next));
      if (residual <= eta * residual0 || residual <= residual_floor) break;
      direction = z + (rz_next / rz) * direction;
      rz = rz_next;
    }
    summary->num_cg_iterations += cg_iterations;
    bool is_steepest = p.isZero(0.0);
    Eigen::VectorXd d = is_steepest ? steepest : p;
    box.CompleteDirection(x, g, mask, &d);
    if (!(g.dot(d) < 0.0) && !is_steepest) {
      is_steepest = true;
      d = steepest;
      box.CompleteDirection(x, g, mask, &d);
    }
    if (!(g.dot(d) < 0.0)) {
      monitor.Finish(TerminationType::kLineSearchFailure,
                     "no descent direction; the gradient is zero on the free variables to "
                     "rounding");
      break;
    }
    // The Newton step has its natural length 1; a steepest-descent fallback gets the L-BFGS
    // first-step scaling.
    double initial_step = is_steepest ? std::min(1.0, 1.0 / std::sqrt(-g.dot(d))) : 1.0;
    BoxStep step = BoxLineSearch(&monitor, x, f, g, d, initial_step, options.line_search_curvature);
    if (!step.ok() && !is_steepest && monitor.EvaluationsLeft()) {
      d = steepest;
      box.CompleteDirection(x, g, mask, &d);
      initial_step = std::min(1.0, 1.0 / std::sqrt(std::max(1e-300, -g.dot(d))));
      step = BoxLineSearch(&monitor, x, f, g, d, initial_step, options.line_search_curvature);
    }
    if (!step.ok()) {
      monitor.Finish(step.search.status == LineSearchStatus::kEvaluationFailure
                         ? TerminationType::kEvaluationFailure
                         : TerminationType::kLineSearchFailure,
                     "line search: " + step.search.message);
      break;
    }
    IterationRecord record;
    record.cost = step.cost;
    record.cost_change = f - step.cost;
    record.step_norm = (step.c - x).lpNorm<Eigen::Infinity>();
    record.step_size = step.search.step;
    record.inner_iterations = cg_iterations;
    x = step.c;
    g = step.gradient;
    f = step.cost;
    gradient_norm = monitor.StationarityNorm(x, g);
    record.gradient_norm = gradient_norm;
    monitor.Record(record);
    if (monitor.StopAfterStep(record)) break;
  }
  *c = x;
}

}  // namespace ocp
