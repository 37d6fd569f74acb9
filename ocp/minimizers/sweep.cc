#include "ocp/minimizers/sweep.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <string>
#include <vector>

#include "common/deadline.h"
#include "ocp/minimizers/minimizer_monitor.h"

namespace ocp {

namespace {

// A history column whose part orthogonal to the newer columns is below this fraction of its
// length is (nearly) their combination: it and all older columns are dropped. Gradient
// differences carry the integration error of two solves, so a nearly dependent column is
// mostly noise that gamma ~ 1 / (that fraction) would amplify into a wild step. 1e-3 needs the
// fewest evaluations on MP-3b and CH-2 among 1e-8 .. 1e-2 (docs/benchmarks.md §11).
constexpr double kDropTolerance = 1e-3;
// The plain sweep's omega grows by this after a sweep accepted without halving.
constexpr double kRelaxationGrowth = 1.5;
// A rejected plain sweep cuts omega by at least this (adaptive relaxation).
constexpr double kMinCut = 0.01;
// With a non-positive curvature along the first sweep omega grows by this instead.
constexpr double kNoCurvatureGrowth = 4.0;

// The last steps dx_i = c_{i+1} - c_i and gradient changes dg_i = g_{i+1} - g_i, full vectors:
// each iteration restricts them to its own free set, so the history survives changes of the
// active set (the pairs are secants of the smooth map c -> dJ/dc).
class AndersonHistory {
 public:
  explicit AndersonHistory(int capacity) : capacity_(capacity) {}
  bool empty() const { return pairs_.empty(); }
  void Clear() { pairs_.clear(); }
  void Push(Eigen::VectorXd dx, Eigen::VectorXd dg) {
    if (capacity_ == 0) return;
    if (static_cast<int>(pairs_.size()) == capacity_) pairs_.pop_front();
    pairs_.push_back({std::move(dx), std::move(dg)});
  }

  // The accelerated step d = -omega r - sum_j gamma_j (dX_j - omega dR_j) for the masked
  // residual r = m o G^-1 (m o g), with dX_j = m o dx_j, dH_j = m o dg_j, dR_j = m o G^-1 dH_j
  // and gamma = argmin ||r - dR gamma|| in <a, b> = a_H^T b_R (the stationarity norm: the
  // G^-1 metric on gradients, the G metric on L2 residuals). Least squares by modified
  // Gram-Schmidt (twice) from the newest column back, stopping at the first column that is
  // nearly dependent on the newer ones. Returns the number of columns used (0: d is the plain
  // sweep).
  int Step(const Eigen::VectorXd& mask, const Eigen::VectorXd& r, double omega,
           const Objective& objective, Eigen::VectorXd* d) const {
    const int m = static_cast<int>(pairs_.size());
    std::vector<Eigen::VectorXd> q_h, q_r;  // orthonormal basis, both representations
    Eigen::MatrixXd R = Eigen::MatrixXd::Zero(m, m);
    std::vector<int> column;  // history index of each used column, newest first
    for (int j = m - 1; j >= 0; --j) {
      Eigen::VectorXd v_h = pairs_[j].dg.cwiseProduct(mask);
      Eigen::VectorXd v_r = objective.ApplyInverseGram(v_h).cwiseProduct(mask);
      const double length = std::sqrt(std::max(0.0, v_h.dot(v_r)));
      const int k = static_cast<int>(q_h.size());
      for (int pass = 0; pass < 2; ++pass) {
        for (int i = 0; i < k; ++i) {
          const double rij = q_h[i].dot(v_r);
          R(i, k) += rij;
          v_h -= rij * q_h[i];
          v_r -= rij * q_r[i];
        }
      }
      const double rest = std::sqrt(std::max(0.0, v_h.dot(v_r)));
      if (!(length > 0.0) || !(rest > kDropTolerance * length)) break;
      R(k, k) = rest;
      q_h.push_back(v_h / rest);
      q_r.push_back(v_r / rest);
      column.push_back(j);
    }
    const int k = static_cast<int>(column.size());
    *d = -omega * r;
    if (k == 0) return 0;
    Eigen::VectorXd z(k);
    for (int i = 0; i < k; ++i) z[i] = q_h[i].dot(r);
    const Eigen::VectorXd gamma =
        R.topLeftCorner(k, k).triangularView<Eigen::Upper>().solve(z);
    for (int i = 0; i < k; ++i) {
      const Pair& p = pairs_[column[i]];
      const Eigen::VectorXd dR =
          objective.ApplyInverseGram(p.dg.cwiseProduct(mask)).cwiseProduct(mask);
      *d -= gamma[i] * (p.dx.cwiseProduct(mask) - omega * dR);
    }
    return k;
  }

 private:
  struct Pair {
    Eigen::VectorXd dx, dg;
  };
  int capacity_;
  std::deque<Pair> pairs_;
};

}  // namespace

// long: one loop of the sweep (step, acceleration of the history, safeguard, acceptance,
// stopping tests) on one shared iterate and history; split phases would pass that state back
// and forth.
void MinimizeSweep(const MinimizerOptions& options, Objective* objective, Eigen::VectorXd* c,
                   SolverSummary* summary) {
  MinimizerMonitor monitor(options, objective, c, summary);
  const auto start = common::Now();
  const BoxConstraints& box = monitor.box();
  Eigen::VectorXd x = *c, g;
  double f = 0.0;
  std::string error;
  double gradient_norm = 0.0;
  if (!monitor.EvaluateInitialPoint(x, &f, &g, &gradient_norm)) return;

  const double max_omega = options.sweep_relaxation;
  const bool adaptive = options.sweep_adaptive_relaxation;
  double omega = max_omega;
  bool calibrate = adaptive;  // the first accepted plain sweep sets omega from the curvature
  AndersonHistory history(options.sweep_anderson_memory);
  bool stopped = false;
  while (!stopped && !monitor.StopBeforeIteration(f, gradient_norm)) {
    const Eigen::VectorXd mask = box.FreeMask(x, g);
    const Eigen::VectorXd free_gradient = g.cwiseProduct(mask);
    const Eigen::VectorXd residual =
        objective->ApplyInverseGram(free_gradient).cwiseProduct(mask);
    if (calibrate) {
      const double largest = residual.lpNorm<Eigen::Infinity>();
      if (largest > 0.0)
        omega = std::min(omega, std::max(1.0, x.lpNorm<Eigen::Infinity>()) / largest);
    }
    // Accepts a trial that lowers J, or one within the noise of J that lowers the
    // stationarity norm (at the noise floor J alone cannot tell).
    const double noise = options.line_search_cost_noise * std::abs(f);
    double trial_cost = 0.0, trial_norm = 0.0;
    Eigen::VectorXd trial, trial_gradient;
    auto try_point = [&](const Eigen::VectorXd& point) {
      trial = point;
      if (!monitor.Evaluate(trial, &trial_cost, &trial_gradient, &error)) return false;
      if (trial_cost <= f) return true;
      if (!(trial_cost <= f + noise)) return false;
      trial_norm = monitor.StationarityNorm(trial, trial_gradient);
      return trial_norm < gradient_norm;
    };
    int trials = 0, failures = 0, halvings = 0;
    bool accepted = false, accelerated = false;
    // Checked before every trial: a trial cut off by the objective's deadline
    // (Objective::SetDeadline) or refused after a cancel request fails at once, and halving
    // omega after it would not help.
    auto out_of_budget = [&] {
      if (monitor.Cancelled()) {
        monitor.Finish(TerminationType::kInterrupted,
                       "interrupted inside a sweep; the last accepted point is returned");
        return true;
      }
      if (!monitor.EvaluationsLeft()) {
        monitor.Finish(TerminationType::kNoConvergence,
                       "max_evaluations " + std::to_string(options.max_evaluations) +
                           " reached inside a sweep");
        return true;
      }
      const double seconds =
          std::chrono::duration<double>(common::Now() - start).count();
      if (!(seconds > options.time_limit_seconds)) return false;
      monitor.Finish(TerminationType::kTimeLimit,
                     "time limit " + std::to_string(options.time_limit_seconds) +
                         " s exceeded inside a sweep after " + std::to_string(seconds) + " s" +
                         (failures > 0 ? "; last evaluation error: " + error : "") +
                         "; the last accepted point is returned");
      return true;
    };
    if (!history.empty()) {
      if (out_of_budget()) break;
      Eigen::VectorXd d;
      if (history.Step(mask, residual, omega, *objective, &d) > 0) {
        ++trials;
        const int failed_before = static_cast<int>(summary->num_failed_evaluations);
        accepted = accelerated = try_point(box.Project(x + d));
        failures += static_cast<int>(summary->num_failed_evaluations) - failed_before;
      }
      if (!accepted) history.Clear();
    }
    while (!accepted) {
      if (out_of_budget()) {
        stopped = true;
        break;
      }
      if (halvings > options.sweep_max_halvings) {
        monitor.Finish(failures == trials ? TerminationType::kEvaluationFailure
                                          : TerminationType::kLineSearchFailure,
                       "sweep: J did not decrease after " + std::to_string(halvings) +
                           " halvings of omega (now " + std::to_string(omega) + ")" +
                           (failures > 0 ? "; last evaluation error: " + error : ""));
        stopped = true;
        break;
      }
      ++trials;
      const int failed_before = static_cast<int>(summary->num_failed_evaluations);
      accepted = try_point(box.Project(x - omega * residual));
      const bool failed = static_cast<int>(summary->num_failed_evaluations) > failed_before;
      failures += failed ? 1 : 0;
      if (!accepted) {
        // Adaptive: the minimiser of the quadratic through J(0), J'(0) = -||r||^2 and the
        // rejected J(omega), kept within [kMinCut, 1/2] omega; otherwise (and after a failed
        // evaluation) halving.
        double cut = 0.5;
        const double slope = residual.dot(free_gradient);
        const double rise = trial_cost - f + omega * slope;  // = omega^2 kappa ||r||^2 / 2
        if (adaptive && !failed && slope > 0.0 && rise > 0.0)
          cut = std::max(kMinCut, std::min(0.5, 0.5 * omega * slope / rise));
        omega *= cut;
        ++halvings;
      }
    }
    if (!accepted) break;

    IterationRecord record;
    record.cost = trial_cost;
    record.cost_change = f - trial_cost;
    record.step_norm = (trial - x).lpNorm<Eigen::Infinity>();
    record.step_size = omega;
    record.inner_iterations = trials;
    const Eigen::VectorXd dx = trial - x, dg = trial_gradient - g;
    if (!accelerated && calibrate) {
      // Curvature of J along the sweep s = -omega r: s^T (g' - g) / ||s||^2, ||r||^2 = r^T g_F.
      const double curvature =
          -residual.dot(dg) / (omega * std::max(residual.dot(free_gradient), 1e-300));
      omega = curvature > 0.0 ? std::min(max_omega, 1.0 / curvature)
                              : std::min(max_omega, kNoCurvatureGrowth * omega);
      calibrate = false;
    } else if (!accelerated && adaptive && halvings == 0) {
      omega = std::min(max_omega, kRelaxationGrowth * omega);
    }
    history.Push(dx, dg);
    x = trial;
    f = trial_cost;
    g = trial_gradient;
    gradient_norm = monitor.StationarityNorm(x, g);
    record.gradient_norm = gradient_norm;
    monitor.Record(record);
    stopped = monitor.StopAfterStep(record);
  }
  *c = x;
}

}  // namespace ocp
