// A linear equation on body coordinates: sum_k c_k q_k - constant = 0 (one row, zero Hessian).
// Each term names a body, a coordinate of it (0 = x, 1 = y, 2 = theta) and a coefficient; a
// coordinate may appear in several terms (the coefficients add). Used for couplings such as the
// sliding masses' x2 - x1 = 0. With M q'' - Phi_q^T lambda = f the multiplier "f" adds the
// generalized force c_k * lambda to coordinate q_k.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "dae/constraint.h"

namespace dae {

struct LinearTerm {
  int body = 0;
  int coordinate = 0;  // 0: x, 1: y, 2: theta
  double coefficient = 0.0;
};

class LinearConstraint : public Constraint {
 public:
  LinearConstraint(std::string name, std::vector<LinearTerm> terms, double constant = 0.0);

  int size() const override { return 1; }
  std::vector<int> bodies() const override { return bodies_; }
  std::vector<std::string> multiplier_suffixes() const override { return {"f"}; }
  void Calc(const Eigen::VectorXd& ql, ConstraintData* data) const override;
  void CalcFirstOrder(const Eigen::VectorXd& ql, ConstraintData* data) const override;
  // Linear: no third derivatives.
  void AddThirdOrder(const Eigen::VectorXd&, const Eigen::VectorXd&, const Eigen::VectorXd&,
                     Eigen::MatrixXd*) const override {}
  // Numbers: the terms' coefficients in the order given, then the constant.
  int num_numbers() const override { return static_cast<int>(term_local_.size()) + 1; }
  void CalcNumberTangent(const Eigen::VectorXd& ql, const Eigen::VectorXd& dnumbers,
                         Eigen::VectorXd* dphi, Eigen::MatrixXd* djac) const override;

 private:
  std::vector<int> bodies_;
  Eigen::RowVectorXd row_;  // coefficients on the local coordinates
  std::vector<int> term_local_;  // the local coordinate of each term
  double constant_;
};

}  // namespace dae
