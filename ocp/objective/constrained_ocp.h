// A constrained optimal control problem as the constrained solves see it (ocp/constrained_
// verdict.h): an optim::ConstrainedProblem whose rows come from constraint functionals
// (row r = sign_r (g_k - bound_r), k = functional_of_row(r)), with the metric of its variables
// for the stationarity test. ConstrainedControlProblem (the control alone) and
// ConstrainedParametricProblem (with a free final time and design variables) are two.
#pragma once

#include <string>

#include <Eigen/Core>

#include "optim/constrained_problem.h"

namespace ocp {

class ConstrainedOcp : public optim::ConstrainedProblem {
 public:
  // G^-1 b in the variables' metric (the control's Gram matrix; the design's scales).
  virtual Eigen::VectorXd ApplyInverseGram(const Eigen::VectorXd& b) const = 0;
  // The message of the last failed Gradients (empty when it succeeded; its gradients are NaN).
  virtual const std::string& gradient_error() const = 0;
  virtual int functional_of_row(int r) const = 0;
  virtual double sign_of_row(int r) const = 0;
};

}  // namespace ocp
