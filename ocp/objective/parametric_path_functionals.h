// The path and integral constraints of a problem family over z = [c, tf, p]
// (docs/free-time-and-codesign.md §6): their values on a forward solve and their gradients in
// z, for ConstrainedParametricProblem. The grid and the quadrature live in the normalised time
// s = (t - t0) / (tf - t0), like the control: path point i of a grid of N intervals is at
// s_i = i / N for every tf, and each control interval carries 8 Gauss-Legendre points.
//
// A path point h_i = g(t_i, q, v, lambda(q, v, u; p), u; p) at t_i = t0 + s_i (tf - t0):
//
//     dh/dc  = its adjoint's control integral over [t0, t_i] + h_u phi(t_i)
//     dh/dtf = -integral_t0^t_i (a_q^T v + a_v^T M v') dt / (tf - t0) + s_i dg/dt
//     dh/dp  = its adjoint's parameter terms over [t0, t_i] (with the boundary term at t_i)
//              - (a_q^T dq0 + a_v^T M dv0)(t0) + g_lambda^T dlambda/dp + dg/dp
//
// (the adjoint started at t_i from (h_q, h_v), OcpObjective::PointFunctionalGradients with the
// sensitivities of the functionals; in s the point is fixed, so the time-scaling integral up to
// t_i is the whole tf-dependence of the state there; dlambda/dp at the fixed state by
// multiplier_tangent.h; dg/dt, dg/dp the expression's explicit derivatives: PathConstraint::g_t,
// ProblemTangent::path_constraints). At t0 the state depends on p only:
// dh/dp = h_q^T dq0 + h_v^T dv0 + g_lambda^T dlambda/dp + dg/dp.
// An integral I = integral_t0^tf f dt: dI/dc by its adjoint with f as the running term,
// dI/dtf = (I - integral (a_q^T v + a_v^T M v') dt) / (tf - t0) (in s, I = T integral_0^1 f ds),
// dI/dp = its parameter terms - (a_q^T dq0 + a_v^T M dv0)(t0) + integral df/dp dt (explicit,
// by the value's quadrature; lambda's dependence on p is the adjoint's, as for J's running
// cost).
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "dae/trajectory.h"
#include "ocp/objective/parametric_objective.h"
#include "ocp/problem/problem.h"

namespace ocp {

class ParametricPathFunctionals {
 public:
  // The grid and quadrature of problem's path and integral constraints (the problem at the
  // start; the counts and the control grid do not change with z).
  explicit ParametricPathFunctionals(const Problem& problem);

  struct Point {
    int constraint = 0, grid_index = 0;
    double s = 0.0;              // normalised time
    int segment = -1, piece = 0;  // forward segment and control piece with t in (begin, end]
    int time_index = 0;          // into Times()
  };
  const std::vector<Point>& points() const { return points_; }
  int num_points() const { return static_cast<int>(points_.size()); }
  int num_integrals() const { return num_integrals_; }
  bool empty() const { return points_.empty() && num_integrals_ == 0; }

  // The distinct times of the points and quadrature nodes on the horizon [t0, tf], increasing:
  // the outputs the forward solve gives the state at.
  std::vector<double> Times(double t0, double tf) const;
  // The points' values, then the integrals', at the control c of the solve whose states at
  // Times() are `states` (lambda from the augmented system).
  Eigen::VectorXd Values(OcpObjective* o, const Eigen::VectorXd& c,
                         const dae::Trajectory& states) const;
  // On the recording of the last OcpObjective::TerminalFunctionalGradients of objective's
  // current problem at c (with `states` at Times()): the gradients in z of the points `points`
  // and the integrals `integrals` (indices), rows of *point_rows and *integral_rows. False with
  // *error when a solve failed.
  bool Gradients(ParametricObjective* objective, const Eigen::VectorXd& c,
                 const dae::Trajectory& states, const std::vector<int>& points,
                 const std::vector<int>& integrals, Eigen::MatrixXd* point_rows,
                 Eigen::MatrixXd* integral_rows, std::string* error) const;

 private:
  struct Node {  // a quadrature node of the integrals
    int piece = 0, time_index = 0;
    double s = 0.0, weight = 0.0;  // weight in s (times tf - t0 for t)
  };
  static double TimeOf(double t0, double tf, double s) {
    return s >= 1.0 ? tf : t0 + s * (tf - t0);
  }
  static double TimeOf(const Problem& problem, double s) { return TimeOf(problem.t0, problem.tf, s); }
  bool PointRows(ParametricObjective* objective, const Eigen::VectorXd& c,
                 const dae::Trajectory& states, const std::vector<int>& points,
                 Eigen::MatrixXd* rows, std::string* error) const;
  struct PointData;  // a point's state, control, multipliers and derivatives (the .cc)
  bool PointDesignGradient(ParametricObjective* objective, const Point& p, const PointData& d,
                           const AdjointResult& adjoint, Eigen::VectorXd* design,
                           std::string* error) const;
  bool IntegralRows(ParametricObjective* objective, const Eigen::VectorXd& c,
                    const dae::Trajectory& states, const std::vector<int>& integrals,
                    Eigen::MatrixXd* rows, std::string* error) const;

  std::vector<Point> points_;
  std::vector<Node> nodes_;
  std::vector<double> s_;  // the distinct normalised times
  int num_integrals_ = 0;
};

}  // namespace ocp
