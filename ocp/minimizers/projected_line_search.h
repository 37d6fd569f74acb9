// Backtracking line search along the projection arc c(t) = P(c + t d) of a box, used when the
// full step leaves the box (several bounds may become active in one step, which a search
// truncated at the first breakpoint would take one iteration each to find).
// Accepts the first t (t0, then shrinking) with the Armijo condition on the arc
//     J(c(t)) <= J(c) + c1 g^T (c(t) - c),   g^T (c(t) - c) < 0,
// backtracking by safeguarded quadratic interpolation, t <- clamp(t_q, 0.1 t, 0.5 t). A failed
// evaluation halves t. The curvature condition is not tested (phi is only piecewise smooth).
#pragma once

#include <functional>
#include <string>

#include "ocp/minimizers/wolfe_line_search.h"

namespace ocp {

// J(c(t)) and the linear decrease g^T (c(t) - c); false when the evaluation failed.
using ArcSearchFunction =
    std::function<bool(double step, double* value, double* linear_change, std::string* error)>;

// Status kSufficientDecrease on success (step > 0), kNoDecrease or kEvaluationFailure otherwise.
LineSearchResult ProjectedArcSearch(const ArcSearchFunction& phi, double value0,
                                    double initial_step, double sufficient_decrease,
                                    int max_evaluations);

}  // namespace ocp
