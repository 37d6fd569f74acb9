#include "problems/reference/collocation_case.h"

#include <cmath>

#include "common/input_error.h"

namespace problems {
namespace {

CollocationCase PendulumCase(const std::string& id) {
  CollocationCase c;
  c.id = id;
  c.family = CollocationFamily::kPendulum;
  c.x0 = Eigen::Vector2d(-0.5236, 1.0);
  c.theta_target = Eigen::VectorXd::Constant(1, -1.57);
  c.lambda_weight = 1.0;
  return c;
}

CollocationCase ArmCase(const std::string& id) {
  CollocationCase c;
  c.id = id;
  c.family = CollocationFamily::kTwoLinkArm;
  c.x0 = Eigen::Vector4d(-M_PI / 3.0, -M_PI / 6.0, 0.0, 0.0);
  c.theta_target = Eigen::Vector2d::Zero();
  c.lambda_weight = 0.1;
  c.alpha = c.beta = 100.0;
  return c;
}

}  // namespace

CollocationCase CollocationCase::Catalogue(const std::string& id) {
  CollocationCase c;
  if (id == "SM-1c") {
    c.id = id;
    c.family = CollocationFamily::kSlidingMasses;
    c.x0 = Eigen::Vector2d(1.0, 0.0);
    c.lambda_weight = 1.0;
  } else if (id == "PD-2b") {
    c = PendulumCase(id);
    c.alpha = c.beta = 100.0;
  } else if (id == "PD-2c") {
    c = PendulumCase(id);
    c.terminal_state = Eigen::Vector2d(-1.57, 0.0);
  } else if (id == "PD-2d") {
    // Minimum time from hanging at rest to theta = -pi/2 + 1 at rest, |u| <= 150 N m, with a
    // small control cost that makes the optimal control continuous (no chattering, unique u).
    c = PendulumCase(id);
    c.x0 = Eigen::Vector2d(-M_PI / 2.0, 0.0);
    c.lambda_weight = 0.0;
    c.control_weight = 1e-3;
    c.terminal_state = Eigen::Vector2d(-M_PI / 2.0 + 1.0, 0.0);
    c.control_bound = 150.0;
    c.free_tf = true;
    c.tf = 1.0;
    c.tf_lower = 0.2;
    c.tf_upper = 3.0;
    c.tf_weight = 1.0;
  } else if (id == "MP-3b") {
    c = ArmCase(id);
  } else if (id == "MP-3c") {
    c = ArmCase(id);
    c.alpha = c.beta = 0.0;  // the penalty vanishes on the hard terminal equalities anyway
    c.terminal_state = Eigen::Vector4d::Zero();
    c.force_bound = 24.0;
  } else if (id == "MP-3d") {
    c = ArmCase(id);
    c.free_k = true;
    c.k_lower = 0.0;
    c.k_upper = 200.0;
  } else {
    throw common::InputError("CollocationCase", "unknown id '" + id +
                                                "' (SM-1c, PD-2b, PD-2c, PD-2d, MP-3b, MP-3c, MP-3d)");
  }
  return c;
}

void CollocationCase::Validate() const {
  const std::string where = "CollocationCase " + id;
  const int n = nx();
  if (x0.size() != n)
    throw common::InputError(where, "x0 has size " + std::to_string(x0.size()) + ", expected " +
                                        std::to_string(n));
  if (terminal_state.size() != 0 && terminal_state.size() != n)
    throw common::InputError(where, "terminal_state has size " +
                                        std::to_string(terminal_state.size()) + ", expected 0 or " +
                                        std::to_string(n));
  if ((alpha > 0.0 || beta > 0.0) && family != CollocationFamily::kSlidingMasses &&
      theta_target.size() != n / 2)
    throw common::InputError(where, "theta_target has size " +
                                        std::to_string(theta_target.size()) + ", expected " +
                                        std::to_string(n / 2));
  if (!(control_weight > 0.0)) throw common::InputError(where, "control_weight must be positive");
  if (!(lambda_weight >= 0.0) || !(alpha >= 0.0) || !(beta >= 0.0) || !(tf_weight >= 0.0))
    throw common::InputError(where, "lambda_weight, alpha, beta, tf_weight must be non-negative");
  if (!(tf > 0.0)) throw common::InputError(where, "tf must be positive");
  if (free_tf && !(tf_lower > 0.0 && tf_lower <= tf && tf <= tf_upper))
    throw common::InputError(where, "free tf needs 0 < tf_lower <= tf <= tf_upper");
  if (free_k && !(k_lower <= spring_k && spring_k <= k_upper))
    throw common::InputError(where, "free k needs k_lower <= spring_k <= k_upper");
  if (!(control_bound > 0.0) || !(force_bound > 0.0))
    throw common::InputError(where, "control_bound and force_bound must be positive");
}

}  // namespace problems
