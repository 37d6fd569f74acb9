// The first-order necessary conditions of a catalogue problem in minimal coordinates
// (Pontryagin), as the ODE the shooting solver integrates. With the minimal model x' = F(x, u),
// reaction forces lambda(x, u) (affine in u), diagonal weights W_u, W_lambda and
//
//   J = h(x(tf)) + 1/2 int r dt,     r = u^T W_u u + lambda^T W_lambda lambda,
//   h = 1/2 sum_i wq_i (q_i(x) - qd_i)^2 + 1/2 sum_i wv_i (v_i(x) - vd_i)^2   (q, v descriptor),
//   H(x, u, p) = 1/2 r + p^T F,
//
// the extremals satisfy, for y = [x, p]:
//   x' = F(x, u*),   p' = -H_x(x, u*, p),   x(0) = x0,   p(tf) = h_x(x(tf)),
// where H_u = 0 is linear in u because F and lambda are affine in u (Lambda = lambda_u):
//   (W_u + Lambda^T W_lambda Lambda) u* = -(Lambda^T W_lambda lambda(x, 0) + F_u^T p).
// Derivatives come from forward-mode dual numbers on the models' templated functions:
// first order for the right-hand side, nested (second order) for its Jacobian
//   dy'/dy = [F_x + F_u U_x,  F_u U_p;  -(H_xx + H_xu U_x),  -(F_x^T + H_xu U_p)],
//   U_x = -H_uu^-1 H_ux,  U_p = -H_uu^-1 F_u^T  (derivatives of u*(x, p)),
// which is both CVODES's Newton Jacobian and the matrix of its forward sensitivity equations.
#pragma once

#include <memory>

#include <Eigen/Core>

namespace problems {

class MinimalModel;

// Cost data in the form above; vectors sized nu, nlambda, nq.
struct PontryaginCost {
  Eigen::VectorXd control_weight;  // W_u diagonal (must be > 0)
  Eigen::VectorXd lambda_weight;   // W_lambda diagonal (>= 0)
  Eigen::VectorXd q_weight, q_target;  // wq, qd
  Eigen::VectorXd v_weight, v_target;  // wv, vd
};

class PontryaginSystem {
 public:
  virtual ~PontryaginSystem() = default;
  virtual int nx() const = 0;
  virtual int nu() const = 0;
  // y = [x, p] (2 nx).
  virtual void Rhs(const double* y, double* ydot) const = 0;
  // ydot and its Jacobian d ydot / dy (2 nx x 2 nx).
  virtual void Jacobian(const double* y, double* ydot, Eigen::MatrixXd* jac) const = 0;
  virtual Eigen::VectorXd Control(const double* y) const = 0;  // u*(x, p)
  virtual double RunningCost(const double* y) const = 0;       // r(x, u*), not halved
  // h(x), its gradient and Hessian (either pointer may be null).
  virtual double Terminal(const Eigen::VectorXd& x, Eigen::VectorXd* grad,
                          Eigen::MatrixXd* hess) const = 0;
  virtual const MinimalModel& model() const = 0;
};

// Builds the system for a model from problems/minimal (MinimalPendulum, MinimalTwoLinkArm,
// MinimalChain up to 8 links, MinimalSlidingMasses). The system keeps a copy of the model.
// Throws common::InputError on an unsupported model or badly sized cost data.
std::unique_ptr<PontryaginSystem> MakePontryaginSystem(const MinimalModel& model,
                                                       const PontryaginCost& cost);

}  // namespace problems
