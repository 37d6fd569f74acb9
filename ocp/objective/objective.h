// The interface between an optimal control problem and the optimisers: J(c) and dJ/dc for the
// control coefficients c, the bounds on c, and the metric of the control space (the Gram matrix
// G of the control basis, G_kl = integral phi_k phi_l dt), so that G^-1 dJ/dc is the L2 gradient
// of J with respect to u(t): the stationarity residual of Suh's sweep, and a mesh-independent
// initial Hessian for quasi-Newton methods.
#pragma once

#include <chrono>
#include <string>

#include <Eigen/Core>

namespace ocp {

struct EvaluationCounters {
  long forward_solves = 0;
  long backward_solves = 0;
};

// A Gauss-Newton model of the Hessian of J at c, for preconditioning the optimisers:
//
//     H ~ B + R^T R,   B = diag(control_weights) G,   R = dr/dc,
//
// B the exact curvature of the control terms of the running cost (g_uu = W, constant per
// input, so diag(control_weights) commutes with G), and R the Jacobian of the weighted terminal
// residuals r (h = |r|^2 / 2), one row per residual. It leaves out the curvature of the
// dynamics and of the state-dependent running terms, which the quasi-Newton pairs then learn.
struct GaussNewtonModel {
  Eigen::VectorXd control_weights;  // one per coefficient, > 0
  Eigen::MatrixXd R;                // num residuals x num_parameters
};

class Objective {
 public:
  virtual ~Objective() = default;
  virtual int num_parameters() const = 0;
  // Lower and upper bounds on c (-inf / +inf where unbounded).
  virtual Eigen::VectorXd lower_bounds() const = 0;
  virtual Eigen::VectorXd upper_bounds() const = 0;
  // J(c), and dJ/dc when gradient is non-null (one forward and one backward solve).
  // Returns false (with *error set) when the integration failed; never throws for that.
  virtual bool Evaluate(const Eigen::VectorXd& c, double* cost, Eigen::VectorXd* gradient,
                        std::string* error) = 0;
  // Hd = (d2J/dc2) d at c, when the problem can supply it (e.g. a second-order adjoint).
  // Returns false when it cannot (the default); Newton-CG then differences two gradients.
  virtual bool HessianVectorProduct(const Eigen::VectorXd& c, const Eigen::VectorXd& d,
                                    Eigen::VectorXd* Hd) {
    return false;
  }
  // The model above at c (its cost is the objective's: one backward solve per row of R,
  // counted). Returns false with *error empty when the problem has none (no terminal penalty,
  // or an input without a control weight), with *error set when an integration failed.
  virtual bool GaussNewton(const Eigen::VectorXd& c, GaussNewtonModel* model,
                           std::string* error) {
    return false;
  }
  // A wall-clock deadline for the evaluations that follow: an evaluation still running then
  // stops and returns false with a message that says so ("time limit reached during ..."),
  // instead of running on (one wild trial point can cost minutes). time_point::max(): none.
  // MinimizerMonitor sets it from SolverOptions::time_limit_seconds. Default: ignored.
  virtual void SetDeadline(std::chrono::steady_clock::time_point deadline) {}
  // x = G^-1 b with the Gram matrix of the control basis.
  virtual Eigen::VectorXd ApplyInverseGram(const Eigen::VectorXd& b) const = 0;
  virtual const EvaluationCounters& counters() const = 0;
};

}  // namespace ocp
