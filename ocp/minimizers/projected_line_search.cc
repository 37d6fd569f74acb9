#include "ocp/minimizers/projected_line_search.h"

#include <algorithm>
#include <cmath>

namespace ocp {

namespace {
constexpr double kMinShrink = 0.1;
constexpr double kMaxShrink = 0.5;
}  // namespace

LineSearchResult ProjectedArcSearch(const ArcSearchFunction& phi, double value0,
                                    double initial_step, double sufficient_decrease,
                                    int max_evaluations) {
  LineSearchResult result;
  double step = initial_step;
  while (result.evaluations < max_evaluations) {
    ++result.evaluations;
    double value = 0.0, linear = 0.0;
    std::string error;
    if (!phi(step, &value, &linear, &error) || !std::isfinite(value)) {
      ++result.failed_evaluations;
      result.message = error.empty() ? "non-finite value" : error;
      step *= kMaxShrink;
      continue;
    }
    if (linear < 0.0 && value <= value0 + sufficient_decrease * linear) {
      result.status = LineSearchStatus::kSufficientDecrease;
      result.step = step;
      result.value = value;
      result.message.clear();
      return result;
    }
    // Quadratic through value0, slope linear / step at 0 and value at step.
    double next = kMaxShrink * step;
    if (linear < 0.0) {
      const double slope = linear / step;
      const double curvature = (value - value0 - linear) / (step * step);
      if (curvature > 0.0) next = -slope / (2.0 * curvature);
    }
    step = std::min(kMaxShrink * step, std::max(kMinShrink * step, next));
  }
  result.status = result.failed_evaluations == result.evaluations
                      ? LineSearchStatus::kEvaluationFailure
                      : LineSearchStatus::kNoDecrease;
  if (result.status == LineSearchStatus::kNoDecrease)
    result.message = "no step with sufficient decrease on the projection arc after " +
                     std::to_string(result.evaluations) + " trials";
  return result;
}

}  // namespace ocp
