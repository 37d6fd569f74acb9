// An optimal control problem with hard constraints as an optim::ConstrainedProblem
// (docs/constrained-control.md §2): the variables are the objective's (OcpObjective: the
// control coefficients, with their bounds), the cost is J, and every constraint functional of
// Problem::terminal_constraints becomes one row (equality: g - value = 0) or one row per finite
// bound (g - upper <= 0, lower - g <= 0).
//
//   Evaluate   one forward solve (with J's running-cost quadrature); the terminal functionals
//              are read off its end state.
//   Gradients  one forward recording and one backward solve for dJ/dz and one per distinct
//              functional asked for (the two rows of a range share it)
//              (OcpObjective::TerminalFunctionalGradients).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "ocp/objective/constrained_ocp.h"
#include "ocp/objective/ocp_objective.h"
#include "ocp/problem/problem.h"

namespace ocp {

class ConstrainedControlProblem : public ConstrainedOcp {
 public:
  // Validates the problem (common::InputError). start: the initial variables.
  ConstrainedControlProblem(const Problem& problem, const dae::IntegratorOptions& integrator,
                            const Eigen::VectorXd& start,
                            const AdjointOptions& adjoint = AdjointOptions());

  int num_variables() const override { return objective_.num_parameters(); }
  const std::vector<optim::ConstraintInfo>& constraints() const override { return info_; }
  Eigen::VectorXd start() const override { return start_; }
  Eigen::VectorXd lower() const override { return objective_.lower_bounds(); }
  Eigen::VectorXd upper() const override { return objective_.upper_bounds(); }
  std::vector<std::string> variable_names() const override;
  bool Evaluate(const Eigen::VectorXd& z, double* cost, Eigen::VectorXd* values,
                std::string* why) override;
  void Gradients(const std::vector<int>& which, Eigen::VectorXd* cost_gradient,
                 Eigen::MatrixXd* jacobian) override;
  int analyses() const override { return static_cast<int>(objective_.counters().forward_solves); }
  int adjoint_solves() const override {
    return static_cast<int>(objective_.counters().backward_solves);
  }

  // The functional values g_k (not the rows) at the last successful Evaluate, one per
  // Problem::terminal_constraints entry.
  const Eigen::VectorXd& functional_values() const { return g_; }
  // Row r of the constrained problem: which functional, and its sign (+1: g - bound, -1:
  // bound - g).
  int functional_of_row(int r) const override { return rows_[r].functional; }
  double sign_of_row(int r) const override { return rows_[r].sign; }
  OcpObjective& objective() { return objective_; }
  Eigen::VectorXd ApplyInverseGram(const Eigen::VectorXd& b) const override {
    return objective_.ApplyInverseGram(b);
  }
  // The message of the last failed Gradients (empty when it succeeded).
  const std::string& gradient_error() const override { return gradient_error_; }

 private:
  struct Row {
    int functional = 0;
    double sign = 1.0;
    double bound = 0.0;
  };
  Eigen::VectorXd FunctionalValues(const dae::ConsistentState& xf) const;

  std::vector<TerminalConstraint> functionals_;
  OcpObjective objective_;
  Eigen::VectorXd start_, z_, g_;
  std::vector<optim::ConstraintInfo> info_;
  std::vector<Row> rows_;
  std::string gradient_error_;
};

}  // namespace ocp
