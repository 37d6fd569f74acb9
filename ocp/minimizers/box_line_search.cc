#include "ocp/minimizers/box_line_search.h"

#include <algorithm>
#include <string>
#include <vector>

#include "ocp/minimizers/projected_line_search.h"

namespace ocp {

namespace {
struct EvaluatedPoint {
  double step;
  Eigen::VectorXd c, gradient;
  double cost;
};
}  // namespace

BoxStep BoxLineSearch(MinimizerMonitor* monitor, const Eigen::VectorXd& c, double cost,
                      const Eigen::VectorXd& gradient, const Eigen::VectorXd& d,
                      double initial_step, double curvature) {
  const MinimizerOptions& options = monitor->options();
  const BoxConstraints& box = monitor->box();
  const long left = options.max_evaluations - monitor->summary()->num_evaluations;
  const int max_trials =
      static_cast<int>(std::max(1L, std::min<long>(options.line_search_max_evaluations, left)));

  // The search returns only a step; the point and gradient are kept here.
  std::vector<EvaluatedPoint> points;
  auto evaluate = [&](double step, double* value, Eigen::VectorXd* g, std::string* error) {
    Eigen::VectorXd trial = box.Project(c + step * d);
    if (!monitor->Evaluate(trial, value, g, error)) return false;
    points.push_back({step, trial, *g, *value});
    return true;
  };

  BoxStep result;
  const double max_step = box.MaxFeasibleStep(c, d);
  if (initial_step <= max_step) {
    WolfeLineSearchOptions wolfe;
    wolfe.sufficient_decrease = options.line_search_sufficient_decrease;
    wolfe.curvature = curvature;
    wolfe.max_evaluations = max_trials;
    wolfe.cost_noise = options.line_search_cost_noise;
    wolfe.max_step = max_step;
    auto phi = [&](double step, double* value, double* derivative, std::string* error) {
      Eigen::VectorXd g;
      if (!evaluate(step, value, &g, error)) return false;
      *derivative = g.dot(d);
      return true;
    };
    result.search = WolfeLineSearch(phi, cost, gradient.dot(d), initial_step, wolfe);
  } else {
    result.on_arc = true;
    auto phi = [&](double step, double* value, double* linear_change, std::string* error) {
      Eigen::VectorXd g;
      if (!evaluate(step, value, &g, error)) return false;
      *linear_change = gradient.dot(points.back().c - c);
      return true;
    };
    result.search = ProjectedArcSearch(phi, cost, initial_step,
                                       options.line_search_sufficient_decrease, max_trials);
  }
  if (result.ok()) {
    for (auto it = points.rbegin(); it != points.rend(); ++it) {
      if (it->step == result.search.step) {
        result.c = it->c;
        result.gradient = it->gradient;
        result.cost = it->cost;
        break;
      }
    }
  }
  return result;
}

}  // namespace ocp
