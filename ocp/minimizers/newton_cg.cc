#include "ocp/minimizers/newton_cg.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "ocp/minimizers/box_line_search.h"
#include "ocp/objective/gauss_newton_preconditioner.h"
#include "ocp/minimizers/minimizer_monitor.h"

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
    const MinimizerOptions& options = monitor_->options();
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

// The Steihaug-Toint path of one Newton system H_FF p = -g_F: the CG iterates p_0 = 0, p_1, ...
// joined by straight segments (their norm grows monotonically), ending at the last iterate or
// in a ray along a direction of negative curvature. Norms are those of the preconditioner,
// ||v||^2 = v^T M^-1 v = v^T G v (for M = G^-1), from the CG recurrences, so G itself is never
// needed. A rejected trial step is re-cut from the stored path at the smaller radius without
// new Hessian-vector products.
class SteihaugPath {
 public:
  struct Segment {
    Eigen::VectorXd p, Hp, d, Hd;  // start, H start, direction, H direction
    double pp, pd, dd;             // ||p||^2, <p, d>, ||d||^2
    double length;                 // parameter of the next CG iterate; +inf: a ray
  };
  void Clear() { segments_.clear(); }
  bool empty() const { return segments_.empty(); }
  void Add(Segment segment) { segments_.push_back(std::move(segment)); }

  // The point of the path at norm `radius` (or its end, if shorter) and H times it.
  double PointAt(double radius, Eigen::VectorXd* p, Eigen::VectorXd* Hp) const {
    for (size_t k = 0; k < segments_.size(); ++k) {
      const Segment& s = segments_[k];
      const double end2 = std::isfinite(s.length)
                              ? s.pp + 2.0 * s.length * s.pd + s.length * s.length * s.dd
                              : std::numeric_limits<double>::infinity();
      const bool last = k + 1 == segments_.size();
      if (end2 >= radius * radius || (last && !std::isfinite(s.length))) {
        // ||p + t d|| = radius: dd t^2 + 2 pd t + pp - radius^2 = 0, t >= 0.
        const double disc = std::max(0.0, s.pd * s.pd - s.dd * (s.pp - radius * radius));
        double t = (-s.pd + std::sqrt(disc)) / s.dd;
        t = std::max(0.0, std::isfinite(s.length) ? std::min(t, s.length) : t);
        *p = s.p + t * s.d;
        *Hp = s.Hp + t * s.Hd;
        return std::sqrt(std::max(0.0, s.pp + 2.0 * t * s.pd + t * t * s.dd));
      }
      if (last) {
        *p = s.p + s.length * s.d;
        *Hp = s.Hp + s.length * s.Hd;
        return std::sqrt(std::max(0.0, end2));
      }
    }
    return 0.0;
  }

 private:
  std::vector<Segment> segments_;
};

// Trust-region constants (Nocedal & Wright 4.1 / Conn, Gould & Toint): accept when the actual
// decrease is at least kAcceptRatio of the predicted one; shrink to kShrink ||p|| below
// kShrinkRatio, double the radius above kGrowRatio when the step reached the boundary.
constexpr double kAcceptRatio = 1e-4;
constexpr double kShrinkRatio = 0.25;
constexpr double kShrink = 0.25;
constexpr double kGrowRatio = 0.75;
// First radius: this many lengths of the first Cauchy (preconditioned steepest-descent model
// minimiser) step, so the first Newton step is bounded by the scale of the first gradient.
constexpr double kInitialRadiusFactor = 10.0;

}  // namespace

// long: one loop of the trust-region Newton-CG method (model step by Steihaug CG, ratio test,
// radius update, acceptance, stopping tests); every part reads and updates the same iterate,
// radius and model, so split phases would pass most of that state back and forth.
void MinimizeNewtonCg(const MinimizerOptions& options, Objective* objective, Eigen::VectorXd* c,
                      SolverSummary* summary) {
  MinimizerMonitor monitor(options, objective, c, summary);
  const BoxConstraints& box = monitor.box();
  Eigen::VectorXd x = *c, g;
  double f = 0.0;
  std::string error;
  double gradient_norm = 0.0;
  if (!monitor.EvaluateInitialPoint(x, &f, &g, &gradient_norm)) return;
  const double initial_gradient_norm = gradient_norm;

  HessianVectorProduct hessian(&monitor);
  SteihaugPath path;
  double radius = 0.0;  // 0: not yet known
  GaussNewtonSchedule gauss_newton(options.gauss_newton_interval);
  while (!monitor.StopBeforeIteration(f, gradient_norm)) {
    // The radius is in the preconditioner's norm: a rebuilt model is near the old one and keeps
    // it; back to G^-1, the norm is another one.
    if (gauss_newton.Update(objective, x) == GaussNewtonSchedule::Event::kDropped) radius = 0.0;
    const GaussNewtonPreconditioner* model = gauss_newton.model();
    const Eigen::VectorXd mask = box.EpsilonFreeMask(x, g, objective->ApplyInverseGram(g));
    // Preconditioner M = (G^-1)_FF, G^-1 restricted to the free subspace, or the Gauss-Newton
    // model's (P^-1)_FF.
    auto precondition = [&](const Eigen::VectorXd& v) {
      if (model) return model->Apply(v, mask);
      return Eigen::VectorXd(objective->ApplyInverseGram(v.cwiseProduct(mask)).cwiseProduct(mask));
    };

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

    // Steihaug-Toint preconditioned CG, stopped at the trust-region boundary.
    path.Clear();
    Eigen::VectorXd r = -g.cwiseProduct(mask);
    Eigen::VectorXd z = precondition(r);
    const Eigen::VectorXd steepest = z;  // -G^-1 g on F
    double rz = r.dot(z);
    const double residual0 = std::sqrt(std::max(0.0, rz));
    Eigen::VectorXd p = Eigen::VectorXd::Zero(x.size()), Hp = p, direction = z, Hd;
    double pp = 0.0, pd = 0.0, dd = rz;
    int cg_iterations = 0;
    for (int j = 0; j < options.newton_cg_max_cg_iterations; ++j) {
      // Keep one evaluation for the trial step.
      if (monitor.summary()->num_evaluations + 2 > options.max_evaluations) break;
      if (!hessian.Apply(x, g, direction, &Hd)) break;
      ++cg_iterations;
      Hd = Hd.cwiseProduct(mask);
      const double curvature = direction.dot(Hd);
      if (!(curvature > 0.0)) {
        // Negative curvature: follow it to the boundary.
        if (radius == 0.0) radius = std::sqrt(dd);
        path.Add({p, Hp, direction, Hd, pp, pd, dd, std::numeric_limits<double>::infinity()});
        break;
      }
      const double a = rz / curvature;
      if (radius == 0.0) radius = kInitialRadiusFactor * a * std::sqrt(dd);
      path.Add({p, Hp, direction, Hd, pp, pd, dd, a});
      const double pp_next = pp + 2.0 * a * pd + a * a * dd;
      if (pp_next >= radius * radius) break;  // crosses the boundary
      p += a * direction;
      Hp += a * Hd;
      r -= a * Hd;
      z = precondition(r);
      const double rz_next = r.dot(z);
      const double residual = std::sqrt(std::max(0.0, rz_next));
      if (residual <= eta * residual0 || residual <= residual_floor) break;
      const double beta = rz_next / rz;
      pd = beta * (pd + a * dd);
      dd = rz_next + beta * beta * dd;
      direction = z + beta * direction;
      pp = pp_next;
      rz = rz_next;
    }
    summary->num_cg_iterations += cg_iterations;

    // Trial steps on the path, the radius shrinking on rejection.
    const double noise = options.line_search_cost_noise * std::abs(f);
    IterationRecord record;
    bool accepted = false, on_arc = false;
    int trials = 0, failures = 0;
    Eigen::VectorXd x_new, g_new;
    double f_new = 0.0, step_radius = radius;
    while (!path.empty() && trials < options.line_search_max_evaluations &&
           monitor.EvaluationsLeft()) {
      const double norm = path.PointAt(radius, &p, &Hp);
      const double predicted = -(g.dot(p) + 0.5 * p.dot(Hp));
      if (!(predicted > 0.0) || !(norm > 0.0)) break;
      Eigen::VectorXd d = p;
      box.CompleteDirection(x, g, mask, &d);
      if (box.MaxFeasibleStep(x, d) < 1.0) {
        // The step leaves the box: search along the projection arc instead.
        BoxStep step = BoxLineSearch(&monitor, x, f, g, d, 1.0, options.line_search_curvature);
        trials += step.search.evaluations;
        failures += step.search.failed_evaluations;
        if (!step.ok()) break;
        on_arc = true;
        accepted = true;
        x_new = step.c;
        g_new = step.gradient;
        f_new = step.cost;
        step_radius = radius;
        radius = std::max(step.search.step, kShrink) * norm;
        break;
      }
      ++trials;
      const Eigen::VectorXd trial = x + d;
      double f_trial = 0.0;
      Eigen::VectorXd g_trial;
      if (!monitor.Evaluate(trial, &f_trial, &g_trial, &error)) {
        ++failures;
        radius = kShrink * norm;
        continue;
      }
      const double actual = f - f_trial;
      const double ratio = actual / predicted;
      // Below the noise of J the ratio means nothing: accept what is not measurably worse.
      const bool in_noise = predicted <= noise;
      step_radius = radius;
      if (in_noise ? f_trial <= f + noise : ratio >= kAcceptRatio) {
        accepted = true;
        x_new = trial;
        g_new = g_trial;
        f_new = f_trial;
        if (!in_noise && ratio > kGrowRatio && norm >= 0.99 * radius) radius *= 2.0;
        if (!in_noise && ratio < kShrinkRatio) radius = kShrink * norm;
        break;
      }
      radius = kShrink * norm;
    }
    if (!accepted && path.empty() && monitor.EvaluationsLeft()) {
      // Not one Hessian-vector product could be formed: steepest descent with a line search.
      Eigen::VectorXd d = steepest;
      box.CompleteDirection(x, g, mask, &d);
      if (g.dot(d) < 0.0) {
        BoxStep step = BoxLineSearch(&monitor, x, f, g, d,
                                     std::min(1.0, 1.0 / std::sqrt(-g.dot(d))),
                                     options.line_search_curvature);
        trials += step.search.evaluations;
        failures += step.search.failed_evaluations;
        if (step.ok()) {
          accepted = on_arc = true;
          x_new = step.c;
          g_new = step.gradient;
          f_new = step.cost;
        }
      }
    }
    if (!accepted) {
      if (trials > 0 && failures == trials) {
        monitor.Finish(TerminationType::kEvaluationFailure,
                       "trust region: every trial step failed to evaluate; last error: " + error);
      } else {
        monitor.Finish(TerminationType::kLineSearchFailure,
                       "trust region: no acceptable step after " + std::to_string(trials) +
                           " trials (radius " + std::to_string(radius) + ")");
      }
      break;
    }
    record.cost = f_new;
    record.cost_change = f - f_new;
    record.step_norm = (x_new - x).lpNorm<Eigen::Infinity>();
    record.step_size = on_arc ? 0.0 : step_radius;
    record.inner_iterations = cg_iterations;
    x = x_new;
    g = g_new;
    f = f_new;
    gradient_norm = monitor.StationarityNorm(x, g);
    record.gradient_norm = gradient_norm;
    monitor.Record(record);
    if (monitor.StopAfterStep(record)) break;
  }
  *c = x;
}

}  // namespace ocp
