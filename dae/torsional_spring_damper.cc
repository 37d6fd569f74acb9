#include "dae/torsional_spring_damper.h"

#include <cmath>

#include "dae/body.h"
#include "common/input_error.h"

namespace dae {

TorsionalSpringDamper::TorsionalSpringDamper(std::string name, int body_i, int body_j,
                                             double stiffness, double rest_angle, double damping)
    : ForceElement(std::move(name)),
      stiffness_(stiffness),
      rest_angle_(rest_angle),
      damping_(damping) {
  const std::string where = "force '" + this->name() + "'";
  if (!std::isfinite(stiffness) || stiffness < 0.0) {
    throw common::InputError(where, "stiffness must be finite and non-negative, got " +
                                std::to_string(stiffness));
  }
  if (!std::isfinite(damping) || damping < 0.0) {
    throw common::InputError(where, "damping must be finite and non-negative, got " +
                                std::to_string(damping));
  }
  if (!std::isfinite(rest_angle)) throw common::InputError(where, "rest angle must be finite");
  std::vector<double> signs;
  if (body_i != kGround) {
    bodies_.push_back(body_i);
    signs.insert(signs.end(), {0.0, 0.0, 1.0});
  }
  if (body_j != kGround) {
    bodies_.push_back(body_j);
    signs.insert(signs.end(), {0.0, 0.0, -1.0});
  }
  sign_ = Eigen::Map<Eigen::VectorXd>(signs.data(), static_cast<int>(signs.size()));
}

double TorsionalSpringDamper::RelativeAngle(const Eigen::VectorXd& x) const {
  return sign_.dot(x);
}

double TorsionalSpringDamper::PotentialEnergy(const Eigen::VectorXd& ql) const {
  const double phi = RelativeAngle(ql) - rest_angle_;
  return 0.5 * stiffness_ * phi * phi;
}

void TorsionalSpringDamper::Calc(const Eigen::VectorXd& ql, const Eigen::VectorXd& vl,
                                 ForceData* data) const {
  const double tau = -stiffness_ * (RelativeAngle(ql) - rest_angle_) - damping_ * RelativeAngle(vl);
  data->force = tau * sign_;
  data->d_dq = -stiffness_ * sign_ * sign_.transpose();
  data->d_dv = -damping_ * sign_ * sign_.transpose();
}


void TorsionalSpringDamper::CalcNumberTangent(const Eigen::VectorXd& ql,
                                              const Eigen::VectorXd& vl,
                                              const Eigen::VectorXd& dnumbers,
                                              Eigen::VectorXd* dforce) const {
  const double dtau = -dnumbers[0] * (RelativeAngle(ql) - rest_angle_) +
                      stiffness_ * dnumbers[1] - dnumbers[2] * RelativeAngle(vl);
  *dforce = dtau * sign_;
}

}  // namespace dae
