// A nonlinear program with sparse exact first and second derivatives, as a Newton-type
// interior-point solver needs it:
//
//     minimise f(x)  subject to  g_lower <= g(x) <= g_upper,  x_lower <= x <= x_upper.
//
// The Jacobian of g and the Hessian of the Lagrangian sigma f + y^T g (lower triangle) are
// triplets on patterns that do not depend on x. Solved by optim/sparse_ipopt_solver.h (IPOPT in
// full Newton mode); ocp/collocation/collocation_nlp.h is one.
#pragma once

#include <vector>

#include <Eigen/Core>

namespace optim {

class SparseNlp {
 public:
  virtual ~SparseNlp() = default;
  virtual int num_variables() const = 0;
  virtual int num_constraints() const = 0;
  virtual void Bounds(Eigen::VectorXd* x_lower, Eigen::VectorXd* x_upper,
                      Eigen::VectorXd* g_lower, Eigen::VectorXd* g_upper) const = 0;
  virtual Eigen::VectorXd StartingPoint() const = 0;

  virtual double Objective(const Eigen::VectorXd& x) = 0;
  virtual void ObjectiveGradient(const Eigen::VectorXd& x, Eigen::VectorXd* gradient) = 0;
  virtual void Constraints(const Eigen::VectorXd& x, Eigen::VectorXd* g) = 0;

  // Patterns (row, column), fixed; the value functions fill one value per entry, in order.
  virtual const std::vector<int>& JacobianRows() const = 0;
  virtual const std::vector<int>& JacobianCols() const = 0;
  virtual void JacobianValues(const Eigen::VectorXd& x, double* values) = 0;
  // Lower triangle (row >= column).
  virtual const std::vector<int>& HessianRows() const = 0;
  virtual const std::vector<int>& HessianCols() const = 0;
  virtual void HessianValues(const Eigen::VectorXd& x, double sigma, const Eigen::VectorXd& y,
                             double* values) = 0;
};

}  // namespace optim
