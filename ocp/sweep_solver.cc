#include "ocp/sweep_solver.h"

#include <string>

#include "ocp/minimizer_monitor.h"

namespace ocp {

void MinimizeSweep(const SolverOptions& options, Objective* objective, Eigen::VectorXd* c,
                   SolverSummary* summary) {
  MinimizerMonitor monitor(options, objective, c, summary);
  const BoxConstraints& box = monitor.box();
  Eigen::VectorXd x = *c, g;
  double f = 0.0;
  std::string error;
  double gradient_norm = 0.0;
  if (!monitor.EvaluateInitialPoint(x, &f, &g, &gradient_norm)) return;

  double omega = options.sweep_relaxation;
  bool stopped = false;
  while (!stopped && !monitor.StopBeforeIteration(f, gradient_norm)) {
    const Eigen::VectorXd mask = box.FreeMask(x, g);
    const Eigen::VectorXd residual =
        objective->ApplyInverseGram(g.cwiseProduct(mask)).cwiseProduct(mask);
    int trials = 0, failures = 0;
    for (int halvings = 0;; ++halvings) {
      if (!monitor.EvaluationsLeft()) {
        monitor.Finish(TerminationType::kNoConvergence,
                       "max_evaluations " + std::to_string(options.max_evaluations) +
                           " reached inside a sweep");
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
      const Eigen::VectorXd trial = box.Project(x - omega * residual);
      double trial_cost = 0.0;
      Eigen::VectorXd trial_gradient;
      ++trials;
      const bool ok = monitor.Evaluate(trial, &trial_cost, &trial_gradient, &error);
      if (!ok) ++failures;
      if (!ok || trial_cost > f) {
        omega *= 0.5;
        continue;
      }
      IterationRecord record;
      record.cost = trial_cost;
      record.cost_change = f - trial_cost;
      record.step_norm = (trial - x).lpNorm<Eigen::Infinity>();
      record.step_size = omega;
      record.inner_iterations = trials;
      x = trial;
      f = trial_cost;
      g = trial_gradient;
      gradient_norm = monitor.StationarityNorm(x, g);
      record.gradient_norm = gradient_norm;
      monitor.Record(record);
      stopped = monitor.StopAfterStep(record);
      break;
    }
  }
  *c = x;
}

}  // namespace ocp
