#include "ocp/objective/gauss_newton_preconditioner.h"

#include "common/input_error.h"

namespace ocp {

GaussNewtonPreconditioner::GaussNewtonPreconditioner(const GaussNewtonModel& model,
                                                     const Objective& objective)
    : objective_(objective), weights_(model.control_weights), R_(model.R) {
  const int n = objective.num_parameters();
  if (weights_.size() != n || R_.cols() != n)
    throw common::InputError("GaussNewtonModel", "sizes do not match the " + std::to_string(n) +
                                                  " control coefficients");
  if (!(weights_.minCoeff() > 0.0))
    throw common::InputError("GaussNewtonModel", "control weights must be positive");
  Y_.resize(n, R_.rows());
  for (int i = 0; i < R_.rows(); ++i) Y_.col(i) = ApplyInverseBulk(R_.row(i).transpose());
  Eigen::MatrixXd S = R_ * Y_;
  S = 0.5 * (S + S.transpose());
  S.diagonal().array() += 1.0;
  S_.compute(S);
}

Eigen::VectorXd GaussNewtonPreconditioner::ApplyInverseBulk(const Eigen::VectorXd& q) const {
  return objective_.ApplyInverseGram(q).cwiseQuotient(weights_);
}

Eigen::VectorXd GaussNewtonPreconditioner::Apply(const Eigen::VectorXd& q,
                                                 const Eigen::VectorXd& mask) const {
  const Eigen::VectorXd qm = q.cwiseProduct(mask);
  Eigen::VectorXd z = ApplyInverseBulk(qm);
  if (R_.rows() > 0) z -= Y_ * S_.solve(Y_.transpose() * qm);
  return z.cwiseProduct(mask);
}

GaussNewtonSchedule::Event GaussNewtonSchedule::Update(Objective* objective,
                                                       const Eigen::VectorXd& x) {
  if (!active_ || interval_ <= 0 || iteration_++ % interval_ != 0) return Event::kUnchanged;
  GaussNewtonModel gn;
  if (objective->GaussNewton(x, &gn, &error_)) {
    model_ = std::make_unique<GaussNewtonPreconditioner>(gn, *objective);
    return Event::kRebuilt;
  }
  active_ = false;
  const bool had_model = model_ != nullptr;
  model_.reset();
  return had_model ? Event::kDropped : Event::kUnchanged;
}

}  // namespace ocp
