// The inverse of the Gauss-Newton model P = B + R^T R of objective.h (GaussNewtonModel) as an
// initial inverse Hessian for L-BFGS, by the Sherman-Morrison-Woodbury identity:
//
//     P^-1 = B^-1 - Y S^-1 Y^T,   Y = B^-1 R^T,   S = I + R B^-1 R^T,
//
// B^-1 = diag(control_weights)^-1 G^-1 (the Gram solve of the control basis, banded), S of the
// size of the number of terminal residuals (at most 2 nq). Why: the terminal penalties put a
// few very large eigenvalues (alpha, beta times the squared sensitivities of the end state) on
// top of the running cost's bulk; L-BFGS with H0 = gamma G^-1 has to learn each of them from
// its pairs, and on a chain of N links there are 2N of them which the nonlinearity keeps
// changing (CH-32: no convergence in 1377 gradients). With P^-1 the pairs only learn what the
// model leaves out.
#pragma once

#include <memory>
#include <string>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "ocp/objective/objective.h"

namespace ocp {

class GaussNewtonPreconditioner {
 public:
  GaussNewtonPreconditioner(const GaussNewtonModel& model, const Objective& objective);
  // mask .* P^-1 (mask .* q): the free-subspace restriction Z Z^T P^-1 Z Z^T (mask 1 free,
  // 0 held; all ones when unbounded), symmetric positive definite on the free subspace.
  Eigen::VectorXd Apply(const Eigen::VectorXd& q, const Eigen::VectorXd& mask) const;
  int num_residuals() const { return static_cast<int>(R_.rows()); }

 private:
  Eigen::VectorXd ApplyInverseBulk(const Eigen::VectorXd& q) const;  // B^-1 q
  const Objective& objective_;
  Eigen::VectorXd weights_;
  Eigen::MatrixXd R_, Y_;
  Eigen::LDLT<Eigen::MatrixXd> S_;
};

// When the optimisers rebuild the model (SolverOptions::gauss_newton_interval): at their
// iterations 0, interval, 2 interval, ...; for good without it once the objective offers none
// or a rebuild fails (its backward solves, e.g. at the time limit: error() says why).
class GaussNewtonSchedule {
 public:
  enum class Event { kUnchanged, kRebuilt, kDropped };
  explicit GaussNewtonSchedule(int interval) : interval_(interval) {}
  // Call once per iteration, at the current point x.
  Event Update(Objective* objective, const Eigen::VectorXd& x);
  const GaussNewtonPreconditioner* model() const { return model_.get(); }
  const std::string& error() const { return error_; }

 private:
  int interval_;
  int iteration_ = 0;
  bool active_ = true;
  std::unique_ptr<GaussNewtonPreconditioner> model_;
  std::string error_;
};

}  // namespace ocp
