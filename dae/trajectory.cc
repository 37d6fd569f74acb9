#include "dae/trajectory.h"

#include <algorithm>

namespace dae {

void IntegratorStats::Add(const IntegratorStats& o) {
  steps += o.steps;
  residual_evals += o.residual_evals;
  jacobian_evals += o.jacobian_evals;
  factorizations += o.factorizations;
  nonlinear_iters += o.nonlinear_iters;
  error_test_fails += o.error_test_fails;
  nonlinear_conv_fails += o.nonlinear_conv_fails;
}

double Trajectory::MaxConstraintViolation() const {
  return std::max(phi_norm.size() ? phi_norm.maxCoeff() : 0.0,
                  phi_dot_norm.size() ? phi_dot_norm.maxCoeff() : 0.0);
}

}  // namespace dae
