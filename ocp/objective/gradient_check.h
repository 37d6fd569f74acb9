// Checks the gradient of an Objective (the adjoint gradient of an OcpObjective, for instance)
// against finite differences, in two ways:
//
//  1. central differences per coefficient, g_fd,i = (J(c + h_i e_i) - J(c - h_i e_i)) / (2 h_i),
//     h_i = fd_step * max(1, |c_i|); the error is max_i |g_i - g_fd,i| / max_i |g_fd,i|;
//  2. the Taylor test along a direction d: the remainder
//         R(e) = |J(c + e d) - J(c) - e dJ/dc . d|
//     is O(e^2) when the gradient is right and O(e) when it is not; the slope of log R against
//     log e is fitted by least squares over the given steps (2 expected).
//
// Usable from tests and from the command line (the report prints itself).
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "ocp/objective/objective.h"

namespace ocp {

struct GradientCheckOptions {
  // h_i = fd_step * max(1, |c_i|). An integrated J is only smooth in c to about the integration
  // tolerance (adaptive steps), so h must be large enough for that noise, delta_J / h, to stay
  // below the error to be seen; the Richardson extrapolation (4 D(h) - D(2h)) / 3 then keeps
  // the truncation error O(h^4).
  double fd_step = 3e-3;
  bool richardson = true;
  // Coefficients checked by central differences: empty = all of them.
  std::vector<int> components;
  // Taylor test steps (decreasing); empty: no Taylor test.
  std::vector<double> taylor_steps = {1e-1, 3e-2, 1e-2, 3e-3, 1e-3, 3e-4, 1e-4};
  // Taylor direction; empty: a smooth pseudo-random one (sum of a few sines over the
  // coefficient index, per input block), scaled to max |d_i| = direction_scale.
  Eigen::VectorXd direction;
  double direction_scale = 1.0;
  unsigned seed = 1;
};

struct GradientCheckReport {
  bool ok = true;       // false when an evaluation failed (see error)
  std::string error;
  double cost = 0.0;
  Eigen::VectorXd gradient;       // the objective's
  Eigen::VectorXd fd_gradient;    // NaN where not checked
  std::vector<int> components;
  double max_relative_error = 0.0;  // max |g - g_fd| / max |g_fd| over the checked components
  int worst_component = -1;
  // Taylor test.
  Eigen::VectorXd direction;
  std::vector<double> taylor_steps, taylor_remainders;
  double taylor_slope = 0.0;  // least-squares slope of log R vs log e
  std::string log;            // human-readable table of all of the above
};

// Evaluates J and dJ/dc at c, then the finite differences; never throws for failed evaluations.
GradientCheckReport CheckGradient(Objective* objective, const Eigen::VectorXd& c,
                                  const GradientCheckOptions& options = GradientCheckOptions());

// Least-squares slope of log(y) against log(x) (points with y <= 0 are skipped).
double LogLogSlope(const std::vector<double>& x, const std::vector<double>& y);

}  // namespace ocp
