// A catalogue problem (docs/catalogue.md) as plain data for the minimal-coordinate reference
// solver. ReferenceProblem::Catalogue(id) fills every field with the catalogue's values; a
// caller may then change any of them (masses, initial state, weights, targets, tf).
//
// Cost (docs/catalogue.md §1): J = h + 1/2 int r dt with
//   r = control_weight * |u|^2 + lambda_weight * |lambda_c|^2,
//   lambda_c = the multipliers the catalogue's cost counts: SM the tie force only (Suh's lambda),
//              PD, MP, CH every revolute joint's (fx, fy);
//   h = alpha/2 |q(tf) - q_d|^2 + beta/2 |q'(tf) - q'_d|^2 over the descriptor coordinates of
//       every body (PD, MP) or over the link angles only (CH), with q_d = q(theta_target, 0) and
//       q'_d = 0. alpha = beta = 0 means no terminal penalty (SM, PD-2a, MP-3a).
#pragma once

#include <memory>
#include <string>

#include <Eigen/Core>

#include "problems/minimal/minimal_model.h"
#include "problems/reference/pontryagin_system.h"

namespace problems {

enum class ProblemFamily { kSlidingMasses, kPendulum, kTwoLinkArm, kChain };

struct ReferenceProblem {
  std::string id;  // "SM-1a", "SM-1b", "SM-1c", "PD-2a", "PD-2b", "MP-3a", "MP-3b", "CH-<N>"
  ProblemFamily family = ProblemFamily::kPendulum;

  // Model data (only the family's own block is used).
  struct SlidingMasses { double m1 = 10.0, k1 = 20.0, m2 = 5.0, k2 = 10.0; } sm;
  struct Pendulum { double mass = 10.0, half_length = 1.0; } pd;
  struct TwoLinkArm { double m1 = 1.0, l1 = 0.5, m2 = 1.0, l2 = 0.5; } mp;
  struct Chain { int links = 2; double mass = 1.0, half_length = 0.25; } ch;
  double gravity = kGravity;

  Eigen::VectorXd x0;  // minimal initial state [coordinates, rates]
  double tf = 1.0;

  double control_weight = 1.0;
  double lambda_weight = 0.0;
  double alpha = 0.0, beta = 0.0;
  Eigen::VectorXd theta_target;  // one angle per link (PD, MP, CH); unused for SM

  // The catalogue problem `id`; throws common::InputError for an unknown id (CH-N: 1 <= N <= 8).
  static ReferenceProblem Catalogue(const std::string& id);

  // The minimal model and the Pontryagin cost data of this problem, with the terminal weights
  // alpha, beta multiplied by terminal_scale and lambda_weight by lambda_scale (continuation).
  // Throw common::InputError on inconsistent data (sizes, non-positive control weight).
  std::unique_ptr<MinimalModel> MakeModel() const;
  PontryaginCost MakeCost(const MinimalModel& model, double terminal_scale = 1.0,
                          double lambda_scale = 1.0) const;
};

}  // namespace problems
