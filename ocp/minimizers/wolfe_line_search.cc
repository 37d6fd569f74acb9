#include "ocp/minimizers/wolfe_line_search.h"

#include <algorithm>
#include <cmath>

namespace ocp {

double CubicMinimizer(double a, double fa, double da, double b, double fb, double db) {
  const double d1 = da + db - 3.0 * (fa - fb) / (a - b);
  const double discriminant = d1 * d1 - da * db;
  if (!(discriminant >= 0.0)) return std::nan("");
  const double d2 = std::copysign(std::sqrt(discriminant), b - a);
  const double denominator = db - da + 2.0 * d2;
  if (denominator == 0.0) return std::nan("");
  const double t = b - (b - a) * (db + d2 - d1) / denominator;
  return std::isfinite(t) ? t : std::nan("");
}

namespace {

struct Trial {
  double step = 0.0;
  double value = 0.0;
  double derivative = 0.0;
  bool ok = true;
};

// Fraction of the bracket kept clear at each end, so that every zoom trial shrinks it.
constexpr double kZoomSafeguard = 0.1;
// Extrapolation to [t + 1.1 (t - t_prev), t + 4 (t - t_prev)] (More-Thuente) ...
constexpr double kMinExtrapolation = 1.1;
constexpr double kMaxExtrapolation = 4.0;
// ... or up to t + 100 (t - t_prev) when phi' grew from t_prev to t (phi convex there), so the
// cubic is a model worth following: a first step whose length is a guess (L-BFGS's steepest
// descent, 1 / ||G^-1 g||_G) then reaches the line minimum in one extrapolation instead of one
// per factor 4.
constexpr double kMaxModelExtrapolation = 100.0;
// A bracket this narrow relative to the step cannot be resolved in double precision.
constexpr double kRelativeBracketWidth = 1e-12;

}  // namespace

// long: the bracketing phase and the zoom phase of the strong-Wolfe search share the trial
// points, the bracket and the evaluation counter (the lambdas below); kept together so that the
// bracket's invariants can be read in one place.
LineSearchResult WolfeLineSearch(const LineSearchFunction& phi, double value0, double derivative0,
                                 double initial_step, const WolfeLineSearchOptions& options) {
  LineSearchResult result;
  const double c1 = options.sufficient_decrease, c2 = options.curvature;

  auto evaluate = [&](double step, Trial* trial) {
    ++result.evaluations;
    trial->step = step;
    std::string error;
    trial->ok = phi(step, &trial->value, &trial->derivative, &error) &&
                std::isfinite(trial->value) && std::isfinite(trial->derivative);
    if (!trial->ok) {
      ++result.failed_evaluations;
      result.message = error.empty() ? "non-finite value or derivative" : error;
    }
    return trial->ok;
  };
  const double noise = options.cost_noise * std::abs(value0);
  auto decreases = [&](const Trial& t) {
    return t.value <= value0 + c1 * t.step * derivative0 ||
           (t.value <= value0 + noise && t.derivative <= -(1.0 - 2.0 * c1) * derivative0);
  };
  auto higher = [&](const Trial& a, const Trial& b) { return a.value > b.value + noise; };
  auto curved = [&](const Trial& t) { return std::abs(t.derivative) <= -c2 * derivative0; };
  auto accept = [&](const Trial& t, LineSearchStatus status) {
    result.status = status;
    result.step = t.step;
    result.value = t.value;
    result.derivative = t.derivative;
    if (status == LineSearchStatus::kWolfe) result.message.clear();
    return result;
  };

  // Bracketing: lo satisfies sufficient decrease with phi'(lo) (hi - lo) < 0, and hi is a
  // point past the minimiser (too high, ascending, or failed).
  Trial previous{0.0, value0, derivative0, true};
  Trial lo, hi;
  double step = std::min(initial_step, options.max_step);
  bool bracketed = false;
  while (result.evaluations < options.max_evaluations) {
    Trial current;
    if (!evaluate(step, &current) || !decreases(current) ||
        (previous.step > 0.0 && higher(current, previous))) {
      lo = previous;
      hi = current;
      bracketed = true;
      break;
    }
    if (curved(current)) return accept(current, LineSearchStatus::kWolfe);
    if (current.derivative >= 0.0) {
      lo = current;
      hi = previous;
      bracketed = true;
      break;
    }
    if (step >= options.max_step) {
      result.message = "maximum step reached";
      return accept(current, LineSearchStatus::kSufficientDecrease);
    }
    const double width = step - previous.step;
    const double factor =
        current.derivative > previous.derivative ? kMaxModelExtrapolation : kMaxExtrapolation;
    const double low = step + kMinExtrapolation * width, high = step + factor * width;
    double next = CubicMinimizer(previous.step, previous.value, previous.derivative, step,
                                 current.value, current.derivative);
    next = std::isnan(next) ? high : std::min(high, std::max(low, next));
    previous = current;
    step = std::min(next, options.max_step);
  }
  if (!bracketed) {
    result.message = "evaluation budget used while extrapolating";
    return accept(previous, LineSearchStatus::kSufficientDecrease);
  }

  // Zoom: lo has the lowest value (to within the noise) among the points with sufficient
  // decrease.
  while (result.evaluations < options.max_evaluations) {
    const double width = hi.step - lo.step;
    if (std::abs(width) <= kRelativeBracketWidth * std::max(std::abs(lo.step), std::abs(hi.step)))
      break;
    double next = hi.ok ? CubicMinimizer(lo.step, lo.value, lo.derivative, hi.step, hi.value,
                                         hi.derivative)
                        : std::nan("");
    const double a = lo.step + kZoomSafeguard * width, b = hi.step - kZoomSafeguard * width;
    if (std::isnan(next)) next = lo.step + 0.5 * width;
    next = std::min(std::max(a, b), std::max(std::min(a, b), next));
    Trial current;
    if (!evaluate(next, &current) || !decreases(current) || higher(current, lo)) {
      hi = current;
      continue;
    }
    if (curved(current)) return accept(current, LineSearchStatus::kWolfe);
    if (current.derivative * (hi.step - lo.step) >= 0.0) hi = lo;
    lo = current;
  }
  if (lo.step > 0.0) {
    if (result.message.empty()) result.message = "curvature condition not met";
    return accept(lo, LineSearchStatus::kSufficientDecrease);
  }
  result.status = result.failed_evaluations == result.evaluations
                      ? LineSearchStatus::kEvaluationFailure
                      : LineSearchStatus::kNoDecrease;
  if (result.status == LineSearchStatus::kNoDecrease)
    result.message = "no step with sufficient decrease after " +
                     std::to_string(result.evaluations) + " trials";
  return result;
}

}  // namespace ocp
