// The result of ocp::Solve: the optimal control coefficients and, on an output grid, the state,
// the multipliers, the control, the adjoint and the stationarity residual of the final control
// (one more forward and backward solve after the optimiser stopped).
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "dae/trajectory.h"
#include "ocp/adjoint/adjoint_solver.h"

namespace ocp {

struct Solution {
  std::string problem;             // Problem::name
  bool ok = false;                 // the final forward and backward solves succeeded
  std::string message;             // why not, when !ok
  Eigen::VectorXd coefficients;    // c (layout of control_parameterization.h)
  double cost = 0.0;               // J = h + 1/2 int r dt
  double terminal_cost = 0.0;      // h
  double running_cost = 0.0;       // 1/2 int r dt
  Eigen::VectorXd gradient;        // dJ/dc at c
  // On the output grid (right limits at control nodes). trajectory.lambda is IDAS's multipliers
  // (force of body j on body i, dae/constraint.h).
  dae::Trajectory trajectory;
  AdjointTrajectory adjoint;       // a(t) and g_u - B^T a_v
  // Totals over the whole solve (optimiser and final evaluation).
  dae::IntegratorStats forward_stats, backward_stats;
  double forward_seconds = 0.0, backward_seconds = 0.0;
};

}  // namespace ocp
