// Line search for the strong Wolfe conditions on phi(t) = J(c + t d), phi'(0) < 0:
//   sufficient decrease  phi(t) <= phi(0) + c1 t phi'(0)
//   curvature            |phi'(t)| <= c2 |phi'(0)|
// Bracketing with safeguarded cubic extrapolation, then zoom with safeguarded cubic
// interpolation (Nocedal & Wright, Algorithms 3.5 and 3.6; extrapolation bounds as in
// More-Thuente, widened to 100 times the last width while phi' grows, i.e. where phi is convex
// and the cubic a fair model). A failed evaluation at t counts as "too far": t becomes the upper end of the
// bracket and the search bisects toward the last good point, so the step shrinks.
//
// Near a minimiser the decrease of J, O(|g|^2), drowns in the rounding (or integration) error
// of J while the gradient is still informative. Values within cost_noise * |phi(0)| are then
// judged by the derivative (the approximate Wolfe conditions of Hager & Zhang 2005): a trial
// with phi(t) <= phi(0) + cost_noise |phi(0)| and phi'(t) <= (1 - 2 c1) |phi'(0)| counts as a
// sufficient decrease (for a quadratic phi the two tests coincide), and values are compared
// only to within that noise.
#pragma once

#include <functional>
#include <limits>
#include <string>

namespace ocp {

// phi(t) and phi'(t); false when the evaluation failed (*error says why).
using LineSearchFunction =
    std::function<bool(double step, double* value, double* derivative, std::string* error)>;

struct WolfeLineSearchOptions {
  double sufficient_decrease = 1e-4;  // c1
  double curvature = 0.9;             // c2
  int max_evaluations = 20;
  double cost_noise = 1e-8;  // relative
  double max_step = std::numeric_limits<double>::infinity();
};

enum class LineSearchStatus {
  kWolfe,              // both strong Wolfe conditions hold at step
  kSufficientDecrease, // only the first: max_step reached, budget used, or bracket collapsed
  kNoDecrease,         // no trial satisfied sufficient decrease; step = 0
  kEvaluationFailure,  // every trial failed to evaluate; step = 0
};

struct LineSearchResult {
  LineSearchStatus status = LineSearchStatus::kNoDecrease;
  double step = 0.0;
  double value = 0.0;
  double derivative = 0.0;
  int evaluations = 0;
  int failed_evaluations = 0;
  std::string message;  // last evaluation error, or why the search stopped
};

LineSearchResult WolfeLineSearch(const LineSearchFunction& phi, double value0, double derivative0,
                                 double initial_step, const WolfeLineSearchOptions& options);

// Minimiser of the cubic through (a, fa, da) and (b, fb, db); NaN when it has none.
double CubicMinimizer(double a, double fa, double da, double b, double fb, double db);

}  // namespace ocp
