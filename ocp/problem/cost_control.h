// A control as the cost evaluator (ocp/objective/cost_evaluation.h) takes it: u(t), and the input
// values that stand for it in the running-cost scale.
#pragma once

#include <Eigen/Core>

#include "dae/control_function.h"

namespace ocp {

class CostControl : public dae::ControlFunction {
 public:
  // The input values that represent u, one per column (nu x K, K >= 1): the coefficient blocks
  // c_k of a parameterised control (ParameterizedControl), the samples of a table. The scale of
  // the running-cost quadrature is the mean of the running cost over them (RunningCostQuadrature).
  virtual Eigen::MatrixXd RepresentativeInputs() const = 0;
};

}  // namespace ocp
