// Position, velocity, acceleration and kineto-static force analysis of a driven mechanism on a
// grid of the input alpha (docs/mechanism-design.md §1.3), all four with one LU of Phi_q per
// grid point:
//
//   position      Newton on Phi(q, b, alpha_j) = 0 from the previous grid point's q + q' dalpha
//                 (a first-order predictor: the mechanism stays on its assembly branch)
//   velocity      Phi_q q'  = -Phi_alpha alpha'
//   acceleration  Phi_q q'' = -(Phi_q q')_q q' - Phi_alpha alpha''
//   force         Phi_q^T lambda = M q'' - f
//
// The right-hand sides are the residuals of design/state_equations.h with the unknown set to
// zero (each equation is linear in its unknown); Phi_q is that residual's Jacobian in q by dual
// numbers.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/LU>

#include "design/mechanism.h"
#include "design/state_equations.h"

namespace design {

struct AnalysisOptions {
  double position_tolerance = 1e-12;  // on |Phi|_inf, relative to the mechanism's size
  int max_newton_iterations = 30;
  double max_newton_step = 0.5;  // largest change of an angle in one Newton step [rad]
};

struct GridState {
  double alpha = 0.0;
  Eigen::VectorXd q, v, a, lambda;
  Eigen::MatrixXd phi_q;
  Eigen::PartialPivLU<Eigen::MatrixXd> lu;  // of phi_q
};

struct MechanismAnalysis {
  std::vector<GridState> points;
  int newton_iterations = 0;
};

// The mechanism cannot be assembled (Newton does not converge, or Phi_q is singular) at `alpha`;
// `constraint` names the joint or driver with the largest residual at the last iterate.
class AssemblyError : public std::runtime_error {
 public:
  AssemblyError(double alpha, const std::string& constraint, const std::string& what);
  double alpha() const { return alpha_; }
  const std::string& constraint() const { return constraint_; }

 private:
  double alpha_;
  std::string constraint_;
};

// q_start: the guess for the first grid point (the bodies' guesses when empty). Throws
// AssemblyError.
MechanismAnalysis AnalyseMechanism(const MechanismData<double>& data,
                                   const std::vector<double>& alphas, const InputRates& rates,
                                   const AnalysisOptions& options,
                                   const Eigen::VectorXd& q_start = Eigen::VectorXd());

// Phi_q at q by dual numbers (nlambda x nq).
Eigen::MatrixXd PositionJacobian(const MechanismData<double>& data, const Eigen::VectorXd& q,
                                 double alpha);
// The name of constraint row `row` ("pin.fx", "drive").
std::string ConstraintRowName(const MechanismData<double>& data, int row);
// The joint or driver a constraint row belongs to.
std::string ConstraintOfRow(const MechanismData<double>& data, int row);
// "crank.x", ... and "pin.fx", ..., "drive.torque" for outputs.
std::vector<std::string> CoordinateNames(const MechanismData<double>& data);
std::vector<std::string> MultiplierNames(const MechanismData<double>& data);

}  // namespace design
