// One step from c along a descent direction d inside the box, shared by L-BFGS and Newton-CG:
// when the initial step t0 keeps c + t0 d feasible, a strong Wolfe search on c + t d with the
// first breakpoint as maximum step (wolfe_line_search.h); otherwise an Armijo search along the
// projection arc P(c + t d) (projected_line_search.h). Every trial is one Evaluate with gradient,
// so the accepted point arrives with its gradient.
#pragma once

#include <Eigen/Core>

#include "ocp/minimizers/minimizer_monitor.h"
#include "ocp/minimizers/wolfe_line_search.h"

namespace ocp {

struct BoxStep {
  LineSearchResult search;  // status kWolfe / kSufficientDecrease on success
  bool on_arc = false;      // the projected arc search was used
  Eigen::VectorXd c;        // accepted point (unset on failure)
  Eigen::VectorXd gradient;
  double cost = 0.0;
  bool ok() const {
    return search.status == LineSearchStatus::kWolfe ||
           search.status == LineSearchStatus::kSufficientDecrease;
  }
};

// g^T d < 0 required. At most min(line_search_max_evaluations, evaluations left) trials.
// curvature: c2 of the Wolfe search (line_search_curvature unless the caller needs more).
BoxStep BoxLineSearch(MinimizerMonitor* monitor, const Eigen::VectorXd& c, double cost,
                      const Eigen::VectorXd& gradient, const Eigen::VectorXd& d,
                      double initial_step, double curvature);

}  // namespace ocp
