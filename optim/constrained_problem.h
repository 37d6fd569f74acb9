// The constrained optimiser's view of a problem (a mechanism design, a constrained optimal
// control problem): variables b with bounds, a cost psi_0(b), constraints psi_i(b) <= 0 or = 0,
// values for all constraints at once and gradients for those asked for.
//
//   minimise psi_0(b)  subject to  psi_i(b) <= 0 (i inequality), psi_i(b) = 0 (i equality),
//                                  lower <= b <= upper.
//
// A constraint may belong to a parametric group (one functional imposed at every grid point):
// the gradient projection counts only its relative maxima over the grid as active.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

namespace optim {

struct ConstraintInfo {
  std::string name;       // "deviation_above[3]"
  bool equality = false;
  int group = -1;         // parametric group (-1: none)
  int grid_index = -1;    // position in the group's grid
};

class ConstrainedProblem {
 public:
  virtual ~ConstrainedProblem() = default;
  virtual int num_variables() const = 0;
  virtual const std::vector<ConstraintInfo>& constraints() const = 0;
  virtual Eigen::VectorXd start() const = 0;
  virtual Eigen::VectorXd lower() const = 0;  // -infinity: unbounded
  virtual Eigen::VectorXd upper() const = 0;
  virtual std::vector<std::string> variable_names() const = 0;
  // The cost and every constraint value at b. Returns false when b cannot be evaluated (a
  // mechanism that cannot be assembled); *why then says where.
  virtual bool Evaluate(const Eigen::VectorXd& b, double* cost, Eigen::VectorXd* values,
                        std::string* why) = 0;
  // At the b of the last successful Evaluate: the cost gradient and the gradients of the listed
  // constraints (rows of *jacobian, in the order of `which`).
  virtual void Gradients(const std::vector<int>& which, Eigen::VectorXd* cost_gradient,
                         Eigen::MatrixXd* jacobian) = 0;
  // Work counters: analyses (successful or not) and adjoint solves.
  virtual int analyses() const = 0;
  virtual int adjoint_solves() const = 0;
};

}  // namespace optim
