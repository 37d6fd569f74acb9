// Minimal-coordinate ODE models x' = F(t, x, u) of the catalogue problems (docs/catalogue.md),
// x = [generalized coordinates, their rates]. They are the independent side of every comparison
// with the descriptor solver: they share no code with dae/ or ocp/, only the problem data.
//
// Every model also maps its minimal state (and control) to the descriptor quantities, with the
// descriptor model's conventions (docs/catalogue.md §1, dae/constraint.h):
//   q      stacks [x_i, y_i, theta_i] of each body's centre of mass, bodies in catalogue order;
//   q'     the same rates;
//   lambda stacks the multipliers of each joint in catalogue order; for a joint written
//          Phi = (point on body i) - (point on body j) they are the force body j exerts on body i
//          (M q'' - Phi_q^T lambda = f). Each model header names its full vector order.
// Reaction forces come from Newton-Euler on each body given the minimal accelerations.
#pragma once

#include <functional>
#include <vector>

#include <Eigen/Core>

namespace problems {

// Gravity of every catalogue problem (docs/catalogue.md §1), acting along -y.
constexpr double kGravity = 9.81;

class MinimalModel {
 public:
  virtual ~MinimalModel() = default;
  virtual int nx() const = 0;
  virtual int nu() const = 0;
  // Size of the descriptor vectors returned below.
  virtual int nq() const = 0;
  virtual int nlambda() const = 0;

  virtual void Rhs(double t, const Eigen::VectorXd& x, const Eigen::VectorXd& u,
                   Eigen::VectorXd* dx) const = 0;
  virtual Eigen::VectorXd DescriptorPositions(const Eigen::VectorXd& x) const = 0;   // q
  virtual Eigen::VectorXd DescriptorVelocities(const Eigen::VectorXd& x) const = 0;  // q'
  virtual Eigen::VectorXd ReactionForces(double t, const Eigen::VectorXd& x,
                                         const Eigen::VectorXd& u) const = 0;        // lambda
  // Kinetic + potential energy (conserved for u = 0).
  virtual double Energy(const Eigen::VectorXd& x) const = 0;
};

struct MinimalSolution {
  std::vector<double> t;
  Eigen::MatrixXd x;  // nx x nt, column k at t[k]
  long steps = 0;     // CVODE internal steps
  bool ok = true;     // false if CVODE failed; columns from the failure on are NaN
};

// Integrates x' = F(t, x, u(t)) from x(times[0]) = x0 with CVODE (Adams, Newton iteration with a
// dense difference-quotient Jacobian), output interpolated at every entry of `times`
// (nondecreasing). Integration failure is reported in MinimalSolution::ok, invalid input throws
// common::InputError.
MinimalSolution SimulateMinimal(const MinimalModel& m,
                                const std::function<Eigen::VectorXd(double)>& u,
                                const Eigen::VectorXd& x0, const std::vector<double>& times,
                                double rtol = 1e-12, double atol = 1e-14);

}  // namespace problems
