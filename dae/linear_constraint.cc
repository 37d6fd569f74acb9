#include "dae/linear_constraint.h"

#include <algorithm>
#include <cmath>

#include "dae/body.h"
#include "common/input_error.h"

namespace dae {

LinearConstraint::LinearConstraint(std::string name, std::vector<LinearTerm> terms,
                                   double constant)
    : Constraint(std::move(name)), constant_(constant) {
  const std::string where = "joint '" + this->name() + "'";
  if (terms.empty()) throw common::InputError(where, "a linear constraint needs at least one term");
  if (!std::isfinite(constant)) throw common::InputError(where, "constant must be finite");
  for (const LinearTerm& t : terms) {
    if (t.body == kGround) throw common::InputError(where, "a term cannot refer to the ground");
    if (t.coordinate < 0 || t.coordinate > 2) {
      throw common::InputError(where, "coordinate must be 0 (x), 1 (y) or 2 (theta), got " +
                                  std::to_string(t.coordinate));
    }
    if (!std::isfinite(t.coefficient)) throw common::InputError(where, "coefficients must be finite");
    if (std::find(bodies_.begin(), bodies_.end(), t.body) == bodies_.end()) {
      bodies_.push_back(t.body);
    }
  }
  row_ = Eigen::RowVectorXd::Zero(3 * bodies_.size());
  for (const LinearTerm& t : terms) {
    const int b = static_cast<int>(std::find(bodies_.begin(), bodies_.end(), t.body) -
                                   bodies_.begin());
    row_[3 * b + t.coordinate] += t.coefficient;
    term_local_.push_back(3 * b + t.coordinate);
  }
}

void LinearConstraint::Calc(const Eigen::VectorXd& ql, ConstraintData* data) const {
  const int n = static_cast<int>(ql.size());
  CalcFirstOrder(ql, data);
  data->hess.resize(1);
  data->hess[0].setZero(n, n);
}

void LinearConstraint::CalcFirstOrder(const Eigen::VectorXd& ql, ConstraintData* data) const {
  data->phi.resize(1);
  data->phi[0] = row_.dot(ql) - constant_;
  data->jac = row_;
}


void LinearConstraint::CalcNumberTangent(const Eigen::VectorXd& ql,
                                         const Eigen::VectorXd& dnumbers, Eigen::VectorXd* dphi,
                                         Eigen::MatrixXd* djac) const {
  const int nt = static_cast<int>(term_local_.size());
  dphi->setConstant(1, -dnumbers[nt]);
  djac->setZero(1, ql.size());
  for (int k = 0; k < nt; ++k) {
    (*dphi)[0] += dnumbers[k] * ql[term_local_[k]];
    (*djac)(0, term_local_[k]) += dnumbers[k];
  }
}

}  // namespace dae
