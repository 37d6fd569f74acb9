#include "ocp/objective/multiplier_tangent.h"

#include <algorithm>

#include <Eigen/LU>

namespace ocp {

Eigen::VectorXd MultiplierTangent(const dae::DescriptorModel& model,
                                  const dae::ModelTangent& tangent, const Eigen::VectorXd& q,
                                  const Eigen::VectorXd& v, const Eigen::VectorXd& accel,
                                  const Eigen::VectorXd& lambda, double step) {
  const int nq = model.nq(), m = model.nlambda();
  if (m == 0) return Eigen::VectorXd();
  Eigen::VectorXd dphi;
  Eigen::MatrixXd dG, dG_plus, dG_minus;
  dae::ConstraintTangent(model, tangent, q, &dphi, &dG);
  const double s = step / std::max(1.0, v.lpNorm<Eigen::Infinity>());
  dae::ConstraintTangent(model, tangent, q + s * v, &dphi, &dG_plus);
  dae::ConstraintTangent(model, tangent, q - s * v, &dphi, &dG_minus);
  dae::ModelData data = model.CreateData();
  model.CalcDerivatives(q, v, lambda, Eigen::VectorXd::Zero(model.nu()), &data);
  const Eigen::MatrixXd G(data.phi_q);
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(nq + m, nq + m);
  K.topLeftCorner(nq, nq) = model.mass_diagonal().asDiagonal();
  K.topRightCorner(nq, m) = -G.transpose();
  K.bottomLeftCorner(m, nq) = G;
  Eigen::VectorXd rhs(nq + m);
  rhs.head(nq) = dae::ForceTangent(model, tangent, q, v) -
                 tangent.mass_diagonal.cwiseProduct(accel) + dG.transpose() * lambda;
  rhs.tail(m) = -dG * accel - (dG_plus - dG_minus) * v / (2.0 * s);
  return Eigen::PartialPivLU<Eigen::MatrixXd>(K).solve(rhs).tail(m);
}

}  // namespace ocp
