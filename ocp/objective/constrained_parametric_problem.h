// Constraints together with a free final time and/or design variables
// (docs/free-time-and-codesign.md §5, §6, docs/constrained-control.md §8): an
// optim::ConstrainedProblem over z = [c, tf, p] whose cost is ParametricObjective's J(z) and
// whose rows are the constraint functionals' bounds, as ConstrainedControlProblem's
// (equality: g - value = 0; g - upper <= 0, lower - g <= 0), with the bounds of the problem at
// z's (p, tf) (they may be expressions of the variables). The functionals: one per terminal
// constraint, then one per point of every path constraint's grid (uniform in
// s = (t - t0) / (tf - t0), so the points move with tf; one parametric group per constraint),
// then one per integral constraint (ParametricPathFunctionals).
//
// Each terminal functional's gradient is J's formula with zero running cost and h = g_k, from
// its own backward solve on the shared forward recording (OcpObjective::
// TerminalFunctionalGradients, the sensitivities without the cost's parts):
//
//     dg/dc  = the control integral of its adjoint a_k
//     dg/dtf = -integral (a_k,q^T v + a_k,v^T M v') dt / (tf - t0) + dg/dt (explicit, its t)
//     dg/dp  = its parameter terms - (a_k,q^T dq0 + a_k,v^T M dv0)(t0) + dg/dp (explicit)
//
// and a row's is sign (dg - d bound) (ParametricObjective::DesignGradient for the adjoint
// parts, ProblemTangent::terminal_constraints and ProblemFamily::Build's final_time for the
// explicit ones). Path points and integrals: parametric_path_functionals.h.
//
//   Evaluate   one forward solve (J with its running-cost quadrature; g from its end state, the
//              path points and integrals from its states at their times).
//   Gradients  one forward recording, one backward solve for dJ/dz and one per distinct
//              functional asked for (over [t0, t_i] for a path point; none at t0).
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "dae/integrator_options.h"
#include "ocp/objective/constrained_ocp.h"
#include "ocp/objective/parametric_objective.h"
#include "ocp/objective/parametric_path_functionals.h"

namespace ocp {

class ConstrainedParametricProblem : public ConstrainedOcp {
 public:
  // family must outlive the problem. Throws common::InputError as ParametricObjective does,
  // and for path constraints without a forward restart at every control node. The start is ParametricObjective::Start() with the control initial_coefficients when given
  // (empty: the problem's initial guess).
  ConstrainedParametricProblem(const ProblemFamily* family, const DesignSpace& space,
                               double fixed_tf, const dae::IntegratorOptions& integrator,
                               const Eigen::VectorXd& initial_coefficients = Eigen::VectorXd());

  int num_variables() const override { return objective_.num_parameters(); }
  const std::vector<optim::ConstraintInfo>& constraints() const override { return info_; }
  Eigen::VectorXd start() const override { return start_; }
  Eigen::VectorXd lower() const override { return objective_.lower_bounds(); }
  Eigen::VectorXd upper() const override { return objective_.upper_bounds(); }
  std::vector<std::string> variable_names() const override;
  bool Evaluate(const Eigen::VectorXd& z, double* cost, Eigen::VectorXd* values,
                std::string* why) override;
  // A failed solve leaves NaN gradients and gradient_error() says why.
  void Gradients(const std::vector<int>& which, Eigen::VectorXd* cost_gradient,
                 Eigen::MatrixXd* jacobian) override;
  int analyses() const override { return static_cast<int>(objective_.counters().forward_solves); }
  int adjoint_solves() const override {
    return static_cast<int>(objective_.counters().backward_solves);
  }
  Eigen::VectorXd ApplyInverseGram(const Eigen::VectorXd& b) const override {
    return objective_.ApplyInverseGram(b);
  }
  const std::string& gradient_error() const override { return gradient_error_; }
  int functional_of_row(int r) const override { return rows_[r].functional; }
  double sign_of_row(int r) const override { return rows_[r].sign; }

  ParametricObjective& objective() { return objective_; }
  // The functional values at the last successful Evaluate: one per Problem::
  // terminal_constraints entry, then the path points' (path_functionals().points()), then the
  // integrals'.
  const Eigen::VectorXd& functional_values() const { return g_; }
  int num_terminal_functionals() const { return num_terminal_; }
  int first_integral_functional() const { return num_terminal_ + path_.num_points(); }
  const ParametricPathFunctionals& path_functionals() const { return path_; }

 private:
  struct Row {
    int functional = 0;
    double sign = 1.0;  // +1: g - upper (or the value), -1: lower - g
  };
  double Bound(const Row& row) const;
  // The bounds of functional f (of the current problem) and their tangent along variable j.
  void Bounds(int f, double* lower, double* upper) const;
  void BoundTangents(int f, const ProblemTangent& t, double* lower, double* upper) const;
  void AddRows(const std::string& name, int f, double lower, double upper, int group,
               int grid_index);
  // The explicit part of functional f's (tf, p) gradient at the end state (q, v).
  Eigen::VectorXd ExplicitDesignGradient(int f, const Eigen::VectorXd& q,
                                         const Eigen::VectorXd& v) const;
  bool FunctionalGradients(const std::vector<int>& needed, Eigen::VectorXd* cost_gradient,
                           Eigen::MatrixXd* functionals);

  ParametricObjective objective_;
  ParametricPathFunctionals path_;
  int num_terminal_ = 0, num_path_constraints_ = 0;
  dae::Trajectory states_;  // at path_.Times(), of the last successful Evaluate
  Eigen::VectorXd start_, z_, g_;
  std::vector<optim::ConstraintInfo> info_;
  std::vector<Row> rows_;
  std::vector<bool> equality_;  // of each constraint (terminal, path, integral) at the start
  std::string gradient_error_;
};

}  // namespace ocp
