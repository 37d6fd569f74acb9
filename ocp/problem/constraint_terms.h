// Constraint functionals of an optimal control problem (docs/constrained-control.md §1, §6):
//
//     terminal:  lower <= g(q(tf), v(tf)) <= upper   (lower == upper: an equality)
//     path:      lower <= g(t_i, q, v, lambda, u)(t_i) <= upper  at every point t_i of a grid
//     integral:  lower <= integral_t0^tf f(q, v, lambda, u) dt <= upper
//
// g is any smooth function of the final coordinates and velocities with its exact gradient
// (g_q, g_v); the problem file reader builds it from an expression in dual mode. Each
// functional's gradient with respect to the optimisation variables is its own adjoint solve: the
// adjoint of the cost h = g(x(tf)) with no running term, whose terminal conditions the projector
// makes consistent with the constraints exactly as for the cost (ConstrainedControlProblem).
#pragma once

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "ocp/problem/cost_terms.h"

namespace ocp {

// g at (q, v) and, for non-null outputs, its gradient (g_q, g_v; sized nq by the callee).
using TerminalFunction = std::function<double(const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                                              Eigen::VectorXd* g_q, Eigen::VectorXd* g_v)>;

// g at one point of the motion, lambda the augmented system's multipliers at (q, v, u), and,
// for non-null outputs, its partial derivatives (sized by the callee).
using PointFunction = std::function<double(
    double t, const Eigen::VectorXd& q, const Eigen::VectorXd& v, const Eigen::VectorXd& lambda,
    const Eigen::VectorXd& u, Eigen::VectorXd* g_q, Eigen::VectorXd* g_v,
    Eigen::VectorXd* g_lambda, Eigen::VectorXd* g_u)>;

// A partial derivative of a PointFunction (in t or along a parameter) at a fixed point.
using PointPartial = std::function<double(double t, const Eigen::VectorXd& q,
                                          const Eigen::VectorXd& v, const Eigen::VectorXd& lambda,
                                          const Eigen::VectorXd& u)>;

struct TerminalConstraint {
  std::string name;  // names the constraint in messages and outputs ("theta_end")
  TerminalFunction g;
  double lower = -INFINITY;  // -inf: no lower bound
  double upper = INFINITY;   // +inf: no upper bound
  bool equality() const { return lower == upper; }
};

// A path constraint: one inequality (or equality) row per grid point t_i = t0 + i (tf - t0) /
// grid, i = 0 .. grid (0: the control's nodes); each point functional's adjoint starts at t_i.
//
// With aggregate_rho > 0 the grid's rows are replaced by Kreisselmeier-Steinhauser aggregates
// (docs/constrained-control.md §6.3): the grid points split into `windows` runs of consecutive
// points (sizes differing by at most one), and each run gives one row per finite bound,
//
//     upper:  KS(g_i - upper) = (1/rho) log sum_i exp(rho (g_i - upper)) <= 0,
//     lower:  KS(lower - g_i) <= 0,
//
// whose gradient is the softmax-weighted sum of the points' gradients: one backward solve per
// row (AdjointSolver::SolveFromPoints), whatever the number of points. KS >= max, and KS <= max
// + log(n) / rho: the aggregate is conservative by at most log(n) / rho. Not for equalities.
struct PathConstraint {
  std::string name;
  PointFunction g;
  double lower = -INFINITY;
  double upper = INFINITY;
  int grid = 0;  // intervals of the grid; 0: the control's
  double aggregate_rho = 0.0;  // > 0: KS aggregates with this rho (units: 1 / g); 0: one row per point
  int windows = 1;             // aggregate rows per bound (runs of consecutive grid points)
  // dg/dt at a fixed state (for a free final time: the grid points move with tf); null: g does
  // not use t.
  PointPartial g_t;
  bool equality() const { return lower == upper; }
  bool aggregated() const { return aggregate_rho > 0.0; }
};

// An integral constraint: its value by Gauss-Legendre quadrature on the forward solve (8 points
// per control interval), its gradient one adjoint solve with f as the running cost
// (CostFunctional::AddGeneral). lambda: the augmented system's multipliers.
struct IntegralConstraint {
  std::string name;
  RunningFunction g;
  double lower = -INFINITY;
  double upper = INFINITY;
  bool equality() const { return lower == upper; }
};

// Throws common::InputError (where = "constraint '<name>'") for an empty name or function, a
// NaN or a lower > upper, both bounds infinite, and duplicate names (across both kinds); for a
// path constraint also a grid < 0, and for an aggregated one an equality, a rho that is not
// finite, or windows < 1 or above the grid's points (intervals: the control's, for grid 0).
void ValidateConstraints(const std::vector<TerminalConstraint>& constraints,
                         const std::vector<PathConstraint>& path = {}, int intervals = 0,
                         const std::vector<IntegralConstraint>& integral = {});

}  // namespace ocp
