// Terminal constraints together with a free final time and/or design variables
// (docs/free-time-and-codesign.md §5, docs/constrained-control.md §7): an
// optim::ConstrainedProblem over z = [c, tf, p] whose cost is ParametricObjective's J(z) and
// whose rows are the terminal functionals' bounds, as ConstrainedControlProblem's
// (equality: g - value = 0; g - upper <= 0, lower - g <= 0), with the bounds of the problem at
// z's (p, tf) (they may be expressions of the variables).
//
// Each functional's gradient is J's formula with zero running cost and h = g_k, from its own
// backward solve on the shared forward recording (OcpObjective::TerminalFunctionalGradients,
// the sensitivities without the cost's parts):
//
//     dg/dc  = the control integral of its adjoint a_k
//     dg/dtf = -integral (a_k,q^T v + a_k,v^T M v') dt / (tf - t0) + dg/dt (explicit, its t)
//     dg/dp  = its parameter terms - (a_k,q^T dq0 + a_k,v^T M dv0)(t0) + dg/dp (explicit)
//
// and a row's is sign (dg - d bound) (ParametricObjective::DesignGradient for the adjoint
// parts, ProblemTangent::terminal_constraints and ProblemFamily::Build's final_time for the
// explicit ones).
//
//   Evaluate   one forward solve (J with its running-cost quadrature; g from its end state).
//   Gradients  one forward recording, one backward solve for dJ/dz and one per distinct
//              functional asked for.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "dae/integrator_options.h"
#include "ocp/objective/constrained_ocp.h"
#include "ocp/objective/parametric_objective.h"

namespace ocp {

class ConstrainedParametricProblem : public ConstrainedOcp {
 public:
  // family must outlive the problem. Throws common::InputError as ParametricObjective does,
  // and for path constraints (not imposed with a free final time or design variables). The
  // start is ParametricObjective::Start() with the control initial_coefficients when given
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
  // g_k at the last successful Evaluate, one per Problem::terminal_constraints entry.
  const Eigen::VectorXd& functional_values() const { return g_; }

 private:
  struct Row {
    int functional = 0;
    double sign = 1.0;  // +1: g - upper (or the value), -1: lower - g
  };
  double Bound(const Row& row) const;
  // The explicit part of functional f's (tf, p) gradient at the end state (q, v).
  Eigen::VectorXd ExplicitDesignGradient(int f, const Eigen::VectorXd& q,
                                         const Eigen::VectorXd& v) const;
  bool FunctionalGradients(const std::vector<int>& needed, Eigen::VectorXd* cost_gradient,
                           Eigen::MatrixXd* functionals);

  ParametricObjective objective_;
  Eigen::VectorXd start_, z_, g_;
  std::vector<optim::ConstraintInfo> info_;
  std::vector<Row> rows_;
  std::vector<bool> equality_;  // of each functional at the start
  std::string gradient_error_;
};

}  // namespace ocp
