#include "ocp/minimizers/lbfgs.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <string>

#include "common/input_error.h"
#include "ocp/minimizers/box_line_search.h"
#include "ocp/objective/gauss_newton_preconditioner.h"
#include "ocp/minimizers/minimizer_monitor.h"

namespace ocp {

namespace {

// Pairs with s^T y below this fraction of |g^T s| carry no usable curvature.
constexpr double kMinCurvatureRatio = 1e-8;
// A reduced pair is skipped when its cosine s^T y / (|s| |y|) is below this.
constexpr double kMinReducedCosine = 1e-12;
// Wolfe c2 of a steepest-descent step (empty memory): its length is a guess, and a nearly
// exact line minimum makes the first pair, and with it gamma, right (docs/benchmarks.md §11).
constexpr double kFirstStepCurvature = 0.1;

class LbfgsMemory {
 public:
  explicit LbfgsMemory(int capacity) : capacity_(capacity) {}
  bool empty() const { return pairs_.empty(); }
  void Clear() { pairs_.clear(); }

  // The newest `capacity` pairs of *pairs (sizes checked by the caller), and back.
  void Load(const LbfgsPairs& pairs) {
    for (size_t i = 0; i < pairs.s.size(); ++i) {
      if (static_cast<int>(pairs_.size()) == capacity_) pairs_.pop_front();
      pairs_.push_back({pairs.s[i], pairs.y[i]});
    }
  }
  void Save(LbfgsPairs* pairs) const {
    pairs->s.clear();
    pairs->y.clear();
    for (const Pair& p : pairs_) {
      pairs->s.push_back(p.s);
      pairs->y.push_back(p.y);
    }
  }

  // Stores (s, y) when it has positive curvature; returns whether it did.
  bool Update(const Eigen::VectorXd& s, const Eigen::VectorXd& y, const Eigen::VectorXd& g) {
    const double sy = s.dot(y);
    if (!(sy > kMinCurvatureRatio * std::abs(g.dot(s)))) return false;
    if (static_cast<int>(pairs_.size()) == capacity_) pairs_.pop_front();
    pairs_.push_back({s, y});
    return true;
  }

  // -H_FF g_F on the free mask (1 free, 0 held), zero outside F.
  // H0 = gamma G^-1, or P^-1 of the Gauss-Newton model when there is one.
  Eigen::VectorXd Direction(const Eigen::VectorXd& g, const Eigen::VectorXd& mask,
                            const Objective& objective,
                            const GaussNewtonPreconditioner* model) const {
    const int m = static_cast<int>(pairs_.size());
    std::vector<Eigen::VectorXd> s(m), y(m);
    std::vector<double> rho(m, 0.0), alpha(m, 0.0);
    for (int i = 0; i < m; ++i) {
      s[i] = pairs_[i].s.cwiseProduct(mask);
      y[i] = pairs_[i].y.cwiseProduct(mask);
      const double sy = s[i].dot(y[i]);
      if (sy > kMinReducedCosine * s[i].norm() * y[i].norm() && sy > 0.0) rho[i] = 1.0 / sy;
    }
    Eigen::VectorXd q = g.cwiseProduct(mask);
    for (int i = m - 1; i >= 0; --i) {
      if (rho[i] == 0.0) continue;
      alpha[i] = rho[i] * s[i].dot(q);
      q -= alpha[i] * y[i];
    }
    Eigen::VectorXd r;
    if (model) {
      r = model->Apply(q, mask);
    } else {
      // gamma: the largest s^T y / y^T G^-1 y of the memory (see lbfgsb.h).
      double gamma = 0.0;
      for (int i = m - 1; i >= 0; --i) {
        if (rho[i] == 0.0) continue;
        const double yHy = y[i].dot(objective.ApplyInverseGram(y[i]).cwiseProduct(mask));
        if (yHy > 0.0) gamma = std::max(gamma, 1.0 / (rho[i] * yHy));
      }
      if (!(gamma > 0.0)) gamma = 1.0;
      r = gamma * objective.ApplyInverseGram(q).cwiseProduct(mask);
    }
    for (int i = 0; i < m; ++i) {
      if (rho[i] == 0.0) continue;
      const double beta = rho[i] * y[i].dot(r);
      r += (alpha[i] - beta) * s[i];
    }
    return -r;
  }

 private:
  struct Pair {
    Eigen::VectorXd s, y;
  };
  int capacity_;
  std::deque<Pair> pairs_;
};

}  // namespace

void MinimizeLbfgs(const MinimizerOptions& options, Objective* objective, Eigen::VectorXd* c,
                    SolverSummary* summary) {
  MinimizeLbfgs(options, objective, c, summary, nullptr);
}

// long: one loop of L-BFGS (direction from the memory, line search, pair update, Gauss-Newton
// refresh, stopping tests) on one shared iterate and memory.
void MinimizeLbfgs(const MinimizerOptions& options, Objective* objective, Eigen::VectorXd* c,
                    SolverSummary* summary, LbfgsPairs* pairs) {
  MinimizerMonitor monitor(options, objective, c, summary);
  LbfgsMemory memory(options.lbfgs_memory);
  if (pairs) {
    if (pairs->s.size() != pairs->y.size())
      throw common::InputError("LbfgsPairs", std::to_string(pairs->s.size()) + " s but " +
                                              std::to_string(pairs->y.size()) + " y vectors");
    for (size_t i = 0; i < pairs->s.size(); ++i) {
      if (pairs->s[i].size() != c->size() || pairs->y[i].size() != c->size())
        throw common::InputError("LbfgsPairs", "pair " + std::to_string(i) + " has " +
                                                std::to_string(pairs->s[i].size()) + " / " +
                                                std::to_string(pairs->y[i].size()) +
                                                " entries, c " + std::to_string(c->size()));
    }
    memory.Load(*pairs);
  }
  struct SaveOnExit {
    const LbfgsMemory& memory;
    LbfgsPairs* pairs;
    ~SaveOnExit() {
      if (pairs) memory.Save(pairs);
    }
  } save_on_exit{memory, pairs};
  const BoxConstraints& box = monitor.box();
  Eigen::VectorXd x = *c, g;
  double f = 0.0;
  std::string error;
  double gradient_norm = 0.0;
  if (!monitor.EvaluateInitialPoint(x, &f, &g, &gradient_norm)) return;

  GaussNewtonSchedule gauss_newton(options.gauss_newton_interval);
  while (!monitor.StopBeforeIteration(f, gradient_norm)) {
    // The pairs corrected the previous model; on top of a new one they do harm, so a rebuilt
    // model starts a fresh memory (docs/design.md §5.5).
    if (gauss_newton.Update(objective, x) != GaussNewtonSchedule::Event::kUnchanged)
      memory.Clear();
    const GaussNewtonPreconditioner* model = gauss_newton.model();
    const Eigen::VectorXd mask = box.EpsilonFreeMask(x, g, objective->ApplyInverseGram(g));
    Eigen::VectorXd d = memory.Direction(g, mask, *objective, model);
    box.CompleteDirection(x, g, mask, &d);
    double slope = g.dot(d);
    if (!(slope < 0.0) && !memory.empty()) {
      // Rounding made the quasi-Newton direction useless: start the model again.
      memory.Clear();
      d = memory.Direction(g, mask, *objective, model);
      box.CompleteDirection(x, g, mask, &d);
      slope = g.dot(d);
    }
    if (!(slope < 0.0)) {
      monitor.Finish(TerminationType::kLineSearchFailure,
                     "no descent direction (g^T d = " + std::to_string(slope) +
                         "); the gradient is zero on the free variables to rounding");
      break;
    }
    // With the model the first step is a Gauss-Newton step: unit length.
    const double initial_step =
        memory.empty() && !model ? std::min(1.0, 1.0 / std::sqrt(-slope)) : 1.0;
    const double curvature = memory.empty()
                                 ? std::min(options.line_search_curvature, kFirstStepCurvature)
                                 : options.line_search_curvature;
    BoxStep step = BoxLineSearch(&monitor, x, f, g, d, initial_step, curvature);
    if (!step.ok()) {
      if (!memory.empty()) {
        memory.Clear();
        continue;
      }
      monitor.Finish(step.search.status == LineSearchStatus::kEvaluationFailure
                         ? TerminationType::kEvaluationFailure
                         : TerminationType::kLineSearchFailure,
                     "line search: " + step.search.message);
      break;
    }
    memory.Update(step.c - x, step.gradient - g, g);
    IterationRecord record;
    record.cost = step.cost;
    record.cost_change = f - step.cost;
    record.step_norm = (step.c - x).lpNorm<Eigen::Infinity>();
    record.step_size = step.search.step;
    record.inner_iterations = step.search.evaluations;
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
