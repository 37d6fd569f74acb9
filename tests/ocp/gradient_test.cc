// The adjoint gradient against central finite differences and the Taylor test, on PD-2b and
// MP-3b (reaction forces in the running cost, terminal penalties on all coordinates and
// velocities), at a smooth non-optimal control, piecewise constant and piecewise linear.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "ocp/catalogue_problems.h"
#include "ocp/gradient_check.h"
#include "ocp/ocp_objective.h"

namespace ocp {
namespace {

dae::IntegratorOptions Tight(dae::Formulation f) {
  dae::IntegratorOptions o;
  o.formulation = f;
  o.rtol = 1e-10;
  o.atol = 1e-12;
  return o;
}

// A smooth non-optimal control: u_j(t) = a_j + b_j sin(3 t + j) on the grid.
Eigen::VectorXd SmoothControl(const OcpObjective& obj, double a, double b) {
  const auto& p = obj.parameterization();
  return p.Interpolate([&](double t) {
    Eigen::VectorXd u(p.nu());
    for (int j = 0; j < p.nu(); ++j) u[j] = a * (1 + j) + b * std::sin(3.0 * t + j);
    return u;
  });
}

TEST(Gradient, Pd2bPiecewiseLinearGgl) {
  const Problem problem = MakeCatalogueProblem("PD-2b", ControlKind::kPiecewiseLinear, 10);
  OcpObjective obj(problem, Tight(dae::Formulation::kGGL));
  const Eigen::VectorXd c = SmoothControl(obj, 20.0, 10.0);
  GradientCheckOptions o;
  o.direction_scale = 10.0;
  o.taylor_steps = {1.0, 0.3, 0.1, 0.03, 0.01, 0.003, 0.001};
  const GradientCheckReport r = CheckGradient(&obj, c, o);
  std::printf("%s", r.log.c_str());
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_LT(r.max_relative_error, 1e-6);
  EXPECT_NEAR(r.taylor_slope, 2.0, 0.2);
}

}  // namespace
}  // namespace ocp
