// A smooth non-optimal control for the tests in this folder: u_j(t) = a (1 + j) + b sin(3 t + j),
// as coefficients of the objective's control parameterization.
#pragma once

#include <cmath>

#include <Eigen/Core>

#include "ocp/objective/ocp_objective.h"

namespace ocp_test {

inline Eigen::VectorXd SmoothControl(const ocp::OcpObjective& obj, double a, double b) {
  const auto& p = obj.parameterization();
  return p.Interpolate([&](double t) {
    Eigen::VectorXd u(p.nu());
    for (int j = 0; j < p.nu(); ++j) u[j] = a * (1 + j) + b * std::sin(3.0 * t + j);
    return u;
  });
}

}  // namespace ocp_test
