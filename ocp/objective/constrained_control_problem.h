// An optimal control problem with hard constraints as an optim::ConstrainedProblem
// (docs/constrained-control.md §2, §6): the variables are the objective's (OcpObjective: the
// control coefficients, with their bounds), the cost is J, and every constraint functional
// becomes one row (equality: g - value = 0) or one row per finite bound (g - upper <= 0,
// lower - g <= 0). The functionals: one per Problem::terminal_constraints entry, then one per
// grid point of every Problem::path_constraints entry (the point's rows form one parametric
// group of the optimiser, so that the gradient projection counts only relative maxima), then
// one per Problem::integral_constraints entry (its value by 8-point Gauss-Legendre on every
// control interval from the forward solve's dense output, lambda from the augmented system;
// its gradient one backward solve with the integrand as running cost).
//
//   Evaluate   one forward solve (with J's running-cost quadrature, and the state at the path
//              grid's times from IDAS's dense output); the terminal functionals are read off
//              its end state, the path points off the grid states.
//   Gradients  one forward recording and one backward solve for dJ/dz and one per distinct
//              functional asked for (the two rows of a range share it): over [t0, tf] for a
//              terminal functional (OcpObjective::TerminalFunctionalGradients), over
//              [t0, t_i] for a path point (OcpObjective::PointFunctionalGradients; none at t0).
//              The active-set idea (docs/constrained-control.md §6.3): a path point whose rows
//              are all more than path_active_margin * max(1, |bound|) inside their bounds keeps
//              the gradient last computed for it (IPOPT asks for every row at every iterate;
//              such a row's multiplier is zero), once it has one.
// An aggregated path constraint (PathConstraint::aggregated) keeps its grid points as
// functionals (their values are reported) but gives them no rows: its rows are KS aggregates
// of runs of them, functionals after the integral ones, each gradient one backward solve with
// a jump at every point of its run (OcpObjective::PointSumGradient).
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

  // The functional values g_k (not the rows) at the last successful Evaluate: the terminal
  // constraints', then the path points' (path_point_of_functional).
  const Eigen::VectorXd& functional_values() const { return g_; }
  int num_terminal_functionals() const { return static_cast<int>(functionals_.size()); }
  int first_integral_functional() const {
    return static_cast<int>(functionals_.size() + points_.size());
  }
  int first_aggregate_functional() const {
    return first_integral_functional() + static_cast<int>(integral_.size());
  }
  // An aggregate functional: the KS smooth maximum (side +1) or minimum (side -1) of the
  // path points first .. first + count - 1 (indices into path_points()) of path constraint
  // `constraint`, side * (1/rho) log sum exp(rho side g_i).
  struct Aggregate {
    int constraint = 0, first = 0, count = 0;
    double side = 1.0;
  };
  const std::vector<Aggregate>& aggregates() const { return aggregates_; }
  // A path point: constraint index into Problem::path_constraints, grid index, time, its
  // index into the grid times, the forward segment and control piece with t in (begin, end]
  // (-1 and 0 at t0).
  struct PathPoint {
    int constraint = 0, grid_index = 0, time_index = 0, segment = -1, piece = 0;
    double t = 0.0;
  };
  double path_active_margin = 0.05;
  // Path point gradients computed by adjoint solves so far (not reused ones).
  int path_gradient_solves() const { return path_gradient_solves_; }
  const std::vector<PathPoint>& path_points() const { return points_; }
  // Row r of the constrained problem: which functional, and its sign (+1: g - bound, -1:
  // bound - g).
  int functional_of_row(int r) const override { return rows_[r].functional; }
  double sign_of_row(int r) const override { return rows_[r].sign; }
  OcpObjective& objective() { return objective_; }
  Eigen::VectorXd ApplyInverseGram(const Eigen::VectorXd& b) const override {
    return objective_.ApplyInverseGram(b);
  }
  // The terminal equalities (indices into Problem::terminal_constraints) whose gradients, on the
  // tangent space of the constraint manifold at the final state of the last successful
  // Evaluate, depend on those of the equalities before them (numerical rank, relative
  // tolerance 1e-8): imposed together they have no multipliers, and IPOPT's steps are singular.
  std::vector<int> DependentTerminalEqualities();
  // The message of the last failed Gradients (empty when it succeeded).
  const std::string& gradient_error() const override { return gradient_error_; }

 private:
  struct Row {
    int functional = 0;
    double sign = 1.0;
    double bound = 0.0;
  };
  Eigen::VectorXd FunctionalValues();
  // The state at path point i of the last forward solve, and the control there (left limit).
  void PointState(const PathPoint& p, Eigen::VectorXd* q, Eigen::VectorXd* v,
                  Eigen::VectorXd* u) const;
  bool FarInside(int functional) const;
  void AddRows(const std::string& name, int functional, double lower, double upper, int group,
               int grid_index);
  bool PathGradients(const std::vector<int>& needed, Eigen::MatrixXd* rows);
  void AddAggregates(int constraint, int first_point);
  Eigen::VectorXd AggregateWeights(const Aggregate& a, const Eigen::VectorXd& g,
                                   double* value) const;
  bool AggregateGradients(const std::vector<int>& needed, Eigen::MatrixXd* rows);

  std::vector<TerminalConstraint> functionals_;
  std::vector<PathConstraint> path_;
  std::vector<PathPoint> points_;
  std::vector<IntegralConstraint> integral_;
  std::vector<Aggregate> aggregates_;
  struct QuadraturePoint {
    int time_index = 0, piece = 0;
    double t = 0.0, weight = 0.0;
  };
  std::vector<QuadraturePoint> quadrature_;  // of the integrals, on every control interval
  std::vector<double> times_;  // the distinct grid and quadrature times, increasing
  dae::Trajectory grid_states_;  // at times_, of the last successful Evaluate
  Eigen::MatrixXd path_cache_;   // the last computed gradient of every path point
  std::vector<bool> path_cached_;
  int path_gradient_solves_ = 0;
  OcpObjective objective_;
  Eigen::VectorXd start_, z_, g_;
  std::vector<optim::ConstraintInfo> info_;
  std::vector<Row> rows_;
  std::string gradient_error_;
};

}  // namespace ocp
