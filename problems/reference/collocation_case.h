// A control problem for the collocation reference (collocation_reference.h) as plain data: the
// unconstrained catalogue problems it validates against the Pontryagin reference (SM-1c, PD-2b,
// MP-3b) and the constrained ones of the catalogue's §7 (PD-2c, PD-2d, MP-3c, MP-3d).
// CollocationCase::Catalogue(id) fills every field; a caller may change any of them (targets,
// bounds, weights) to perturb a problem, e.g. to check a multiplier against a difference of J.
//
//   J = tf_weight * tf + h(x(tf)) + 1/2 int_0^tf (control_weight |u|^2 + lambda_weight |lambda_c|^2) dt
//   h = alpha/2 |q(tf) - q_d|^2 + beta/2 |q'(tf)|^2  over every descriptor coordinate (PD, MP),
//       q_d = q(theta_target, 0);
//   lambda_c: SM the tie force, PD and MP every revolute joint's (fx, fy) (docs/catalogue.md §1);
//   x' = F(x, u_eff), u_eff = u + (-k theta_1, 0, ...): a torsional spring ground-link 1 of
//       stiffness k (MP-3d; k = 0 elsewhere) acting on the first coordinate;
//   subject to, when set:
//     x(tf) = terminal_state                              (hard terminal equalities),
//     |u_j| <= control_bound,                             (every input),
//     |(lambda_0, lambda_1)| <= force_bound  for all t    (the first joint's force: PD pin,
//                                                          MP shoulder; gravity included),
//     tf in [tf_lower, tf_upper] when free_tf,  k in [k_lower, k_upper] when free_k.
#pragma once

#include <limits>
#include <string>

#include <Eigen/Core>

namespace problems {

enum class CollocationFamily { kSlidingMasses, kPendulum, kTwoLinkArm };

struct CollocationCase {
  std::string id;  // "SM-1c", "PD-2b", "PD-2c", "PD-2d", "MP-3b", "MP-3c", "MP-3d"
  CollocationFamily family = CollocationFamily::kPendulum;

  // Model data (only the family's own block is used); as in the catalogue.
  struct SlidingMasses { double m1 = 0.5, k1 = 1.0, m2 = 0.5, k2 = 10.0; } sm;
  struct Pendulum { double mass = 10.0, half_length = 1.0; } pd;
  struct TwoLinkArm { double m1 = 1.0, l1 = 0.5, m2 = 1.0, l2 = 0.5; } mp;
  double gravity = 9.81;

  Eigen::VectorXd x0;  // minimal initial state [coordinates, rates]

  // Horizon: fixed tf, or free in [tf_lower, tf_upper] starting from tf.
  double tf = 1.0;
  bool free_tf = false;
  double tf_lower = 0.0, tf_upper = 0.0;
  double tf_weight = 0.0;

  double control_weight = 1.0;
  double lambda_weight = 0.0;
  double alpha = 0.0, beta = 0.0;
  Eigen::VectorXd theta_target;  // one angle per link (PD, MP) for the penalty h

  Eigen::VectorXd terminal_state;  // size nx: hard x(tf) = terminal_state; size 0: none
  double control_bound = std::numeric_limits<double>::infinity();
  double force_bound = std::numeric_limits<double>::infinity();

  double spring_k = 0.0;  // start value when free_k
  bool free_k = false;
  double k_lower = 0.0, k_upper = 0.0;

  // The problem `id`; throws common::InputError for an unknown id.
  static CollocationCase Catalogue(const std::string& id);
  // Throws common::InputError on inconsistent data (sizes, bounds, non-positive weights).
  void Validate() const;
  int nx() const { return family == CollocationFamily::kTwoLinkArm ? 4 : 2; }
  int nu() const { return family == CollocationFamily::kTwoLinkArm ? 2 : 1; }
  bool has_force_bound() const { return force_bound < std::numeric_limits<double>::infinity(); }
};

}  // namespace problems
