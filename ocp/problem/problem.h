// An optimal control problem on a descriptor multibody model (docs/design.md §3):
//
//     minimise J(c) = h(q(tf), v(tf)) + 1/2 * integral_t0^tf r(q, v, lambda, u) dt
//     subject to   M q'' - Phi_q^T lambda = f(q, q', u),  Phi(q) = 0,
//                  q(t0), q'(t0) given (made consistent), u(t) = sum_k c_k phi_k(t),
//                  lower <= c <= upper.
//
// The running terms are the r inside the one-half (docs/catalogue.md §1); the terminal terms
// already carry their own 1/2 (cost_terms.h). t0 and tf are fixed, the final state is free.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "dae/descriptor_model.h"
#include "ocp/problem/control_parameterization.h"
#include "ocp/problem/constraint_terms.h"
#include "ocp/problem/cost_terms.h"

namespace ocp {

struct Problem {
  std::string name;         // e.g. "PD-2b"
  std::string description;  // free text

  std::shared_ptr<const dae::DescriptorModel> model;  // finalized

  double t0 = 0.0;
  double tf = 1.0;

  // Initial state; empty means the model's InitialPositions()/InitialVelocities(). It is made
  // consistent by dae::ForwardIntegrator::MakeConsistent, which keeps the coordinates in held_q
  // and the velocities in held_v exactly as given (pendulum: theta and theta' given, x, y and
  // their rates follow from the constraint).
  Eigen::VectorXd q0;
  Eigen::VectorXd v0;
  std::vector<int> held_q;
  std::vector<int> held_v;
  // Largest change MakeConsistent may make to any coordinate or velocity that is not held;
  // beyond it the initial state is reported as inconsistent (an input error), not silently moved.
  double max_initial_correction = 1e-2;

  ControlSettings control;

  std::vector<RunningTerm> running_cost;
  std::vector<TerminalTerm> terminal_cost;
  // Hard constraints (constraint_terms.h); a problem with any is solved by the constrained
  // minimisers of optim/ (ocp/constrained_solve.h), not by ocp::Minimize.
  std::vector<TerminalConstraint> terminal_constraints;
  std::vector<PathConstraint> path_constraints;
  std::vector<IntegralConstraint> integral_constraints;
  bool has_constraints() const {
    return !terminal_constraints.empty() || !path_constraints.empty() ||
           !integral_constraints.empty();
  }
  // The cost term final_time: J += final_time_weight * (tf - t0) (>= 0; for a free final time,
  // docs/free-time-and-codesign.md).
  double final_time_weight = 0.0;

  // Throws common::InputError naming the culprit ("problem 'PD-2b'", "cost term '<name>'",
  // "control") on: missing or unfinalized model, tf <= t0, wrong sizes of q0/v0/initial guess/
  // bounds, held indices out of range, lower > upper, initial guess outside the bounds, N < 1,
  // a model without inputs, and every invalid cost term (ValidateTerm).
  void Validate() const;

  // Convenience accessors (valid after Validate()).
  Eigen::VectorXd InitialPositions() const;   // q0 or the model's
  Eigen::VectorXd InitialVelocities() const;  // v0 or the model's
  ControlParameterization MakeParameterization() const;
  // The initial coefficient vector (initial_coefficients, else the constant initial_value,
  // else 0).
  Eigen::VectorXd InitialCoefficients() const;
  CostFunctional MakeCost() const;
};

}  // namespace ocp
