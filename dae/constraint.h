// A constraint element (joint): m scalar equations Phi(q) = 0 on the coordinates of one or two
// bodies. Each element evaluates itself on its *local* coordinates (the 3 coordinates of each
// body it touches, in the order of bodies()); the model scatters the dense local blocks into the
// global sparse matrices. Second derivatives are supplied row by row, so that every curvature
// term the solvers need is assembled generically:
//   (Phi_q^T lambda)_q = sum_i lambda_i * hess[i],    (Phi_q v)_q row i = v^T hess[i].
//
// Sign convention: M q'' - Phi_q^T lambda = f. For Phi = (point on body i) - (point on body j)
// the multipliers are the force that body j exerts on body i.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

namespace dae {

struct ConstraintData {
  Eigen::VectorXd phi;                // m
  Eigen::MatrixXd jac;                // m x 3k: dPhi/dq_local
  std::vector<Eigen::MatrixXd> hess;  // m matrices 3k x 3k: d2 Phi_i / dq_local^2 (symmetric)
};

class Constraint {
 public:
  explicit Constraint(std::string name) : name_(std::move(name)) {}
  virtual ~Constraint() = default;

  const std::string& name() const { return name_; }
  // Number of scalar equations m.
  virtual int size() const = 0;
  // Body indices the element touches (kGround excluded), in local-coordinate order.
  virtual std::vector<int> bodies() const = 0;
  // Names of the multipliers, without the joint name: {"fx", "fy"} -> "pin.fx", "pin.fy".
  virtual std::vector<std::string> multiplier_suffixes() const = 0;
  // Evaluates phi, jac and hess at the local coordinates ql (size 3k). data is sized by Calc.
  virtual void Calc(const Eigen::VectorXd& ql, ConstraintData* data) const = 0;
  // phi and jac only (hess is left as it was): what the forward residual needs on every call.
  // The default evaluates everything; elements override it when the Hessians cost extra.
  virtual void CalcFirstOrder(const Eigen::VectorXd& ql, ConstraintData* data) const {
    Calc(ql, data);
  }
  // Third derivatives, contracted: *out += T with T_bc = sum_r w_r sum_a y_a d3 Phi_r /
  // (dq_a dq_b dq_c), i.e. d/dq of (sum_r w_r hess_r) y; symmetric, 3k x 3k (w: m, y: 3k; out
  // sized by the caller). An exact Hessian of a Lagrangian containing w^T Phi_q y (the lifted
  // transcription's Phi_q^T lambda and Phi_q v, ocp/collocation) is assembled from it. Every
  // element supplies it exactly; tests/dae/third_order_test.cc checks it against differences of
  // the analytic hess.
  virtual void AddThirdOrder(const Eigen::VectorXd& ql, const Eigen::VectorXd& w,
                             const Eigen::VectorXd& y, Eigen::MatrixXd* out) const = 0;

  // The element's own data (joint points, coefficients: its "numbers") as seen by parameter
  // sensitivities: num_numbers() of them, in an order each element documents. CalcNumberTangent
  // gives the exact derivatives of phi and of the local Jacobian along dnumbers (a direction in
  // that order) at the local coordinates ql: dphi (m) and djac (m x 3k). An element without
  // numbers (the default) has no tangent.
  virtual int num_numbers() const { return 0; }
  virtual void CalcNumberTangent(const Eigen::VectorXd& ql, const Eigen::VectorXd& dnumbers,
                                 Eigen::VectorXd* dphi, Eigen::MatrixXd* djac) const {
    dphi->setZero(size());
    djac->setZero(size(), ql.size());
  }

 private:
  std::string name_;
};

}  // namespace dae
