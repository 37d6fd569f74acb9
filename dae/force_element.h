// A force element (spring, damper, ...) acting on one or two bodies, evaluated on local
// coordinates and velocities like a Constraint. Gravity and the control inputs are handled by
// the model itself (gravity is constant, inputs enter through the constant input matrix B).
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

namespace dae {

struct ForceData {
  Eigen::VectorXd force;  // 3k generalized forces (fx, fy, torque per body), entering f
  Eigen::MatrixXd d_dq;   // 3k x 3k
  Eigen::MatrixXd d_dv;   // 3k x 3k
};

class ForceElement {
 public:
  explicit ForceElement(std::string name) : name_(std::move(name)) {}
  virtual ~ForceElement() = default;
  const std::string& name() const { return name_; }
  virtual std::vector<int> bodies() const = 0;  // kGround excluded
  // Potential energy (for energy checks); dampers return 0.
  virtual double PotentialEnergy(const Eigen::VectorXd& ql) const = 0;
  virtual void Calc(const Eigen::VectorXd& ql, const Eigen::VectorXd& vl, ForceData* data) const = 0;
  // Second derivatives of y^T force(ql, vl) (y: 3k): *hqq += d2/dql2, *hqv += d2/(dql dvl) (row:
  // q, column: v), *hvv += d2/dvl2, all 3k x 3k and sized by the caller. The exact Hessian of the
  // lifted transcription's Lagrangian (ocp/collocation) needs them; every element supplies them
  // exactly (tests/dae/third_order_test.cc: against differences of d_dq, d_dv).
  virtual void AddSecondOrder(const Eigen::VectorXd& ql, const Eigen::VectorXd& vl,
                              const Eigen::VectorXd& y, Eigen::MatrixXd* hqq, Eigen::MatrixXd* hqv,
                              Eigen::MatrixXd* hvv) const = 0;
  // The element's own data (points, stiffness, ...: its "numbers", in an order each element
  // documents) and the exact derivative of its generalised forces along dnumbers at (ql, vl),
  // for parameter sensitivities. An element without numbers (the default) has no tangent.
  virtual int num_numbers() const { return 0; }
  virtual void CalcNumberTangent(const Eigen::VectorXd& ql, const Eigen::VectorXd& vl,
                                 const Eigen::VectorXd& dnumbers, Eigen::VectorXd* dforce) const {
    dforce->setZero(ql.size());
  }

 private:
  std::string name_;
};

}  // namespace dae
