#include "ocp/adjoint/augmented_system.h"

#include <limits>

namespace ocp {

AugmentedSystem::AugmentedSystem(const dae::DescriptorModel& model)
    : model_(model), fast_(model), data_(model.CreateData()), minv_(model.mass_diagonal().cwiseInverse()) {}

void AugmentedSystem::Solve(const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                            const Eigen::VectorXd& u, Eigen::VectorXd* lambda,
                            Eigen::VectorXd* accel) {
  if (fast_.Solve(q, v, u, lambda, accel)) return;
  SolveGeneral(q, v, u, lambda, accel);
}

void AugmentedSystem::SolveGeneral(const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                                   const Eigen::VectorXd& u, Eigen::VectorXd* lambda,
                                   Eigen::VectorXd* accel) {
  const int nl = model_.nlambda();
  model_.CalcDerivatives(q, v, Eigen::VectorXd::Zero(nl), u, &data_);
  const dae::SparseMatrix& g = data_.phi_q;
  if (nl == 0) {
    lambda->resize(0);
  } else {
    // G M^-1 G^T lambda = -Gv_q v - G M^-1 f.
    const dae::SparseMatrix s = g * minv_.asDiagonal() * dae::SparseMatrix(g.transpose());
    if (!analyzed_) {
      ldlt_.analyzePattern(s);
      analyzed_ = true;
    }
    ldlt_.factorize(s);
    if (ldlt_.info() == Eigen::Success) {
      *lambda = ldlt_.solve(-(data_.phi_q_v_q * v) - g * minv_.cwiseProduct(data_.f));
    } else {
      // Not factorisable (a rank-deficient Jacobian, non-finite entries): NaN multipliers, which
      // every caller's finiteness test reports as a failed evaluation.
      lambda->setConstant(nl, std::numeric_limits<double>::quiet_NaN());
    }
  }
  if (accel) *accel = minv_.cwiseProduct(data_.f + g.transpose() * *lambda);
}

Eigen::VectorXd AugmentedSystem::LambdaRate(const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                                            const Eigen::VectorXd& u,
                                            const Eigen::VectorXd& u_dot, double step) {
  Eigen::VectorXd lam, acc, lp, lm;
  Solve(q, v, u, &lam, &acc);
  const Eigen::VectorXd ud = u_dot.size() ? u_dot : Eigen::VectorXd::Zero(u.size());
  Solve(q + step * v, v + step * acc, u + step * ud, &lp, nullptr);
  Solve(q - step * v, v - step * acc, u - step * ud, &lm, nullptr);
  return (lp - lm) / (2.0 * step);
}

}  // namespace ocp
