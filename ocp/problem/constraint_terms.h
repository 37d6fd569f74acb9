// Constraint functionals of an optimal control problem (docs/constrained-control.md §1):
//
//     terminal:  lower <= g(q(tf), v(tf)) <= upper   (lower == upper: an equality)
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

namespace ocp {

// g at (q, v) and, for non-null outputs, its gradient (g_q, g_v; sized nq by the callee).
using TerminalFunction = std::function<double(const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                                              Eigen::VectorXd* g_q, Eigen::VectorXd* g_v)>;

struct TerminalConstraint {
  std::string name;  // names the constraint in messages and outputs ("theta_end")
  TerminalFunction g;
  double lower = -INFINITY;  // -inf: no lower bound
  double upper = INFINITY;   // +inf: no upper bound
  bool equality() const { return lower == upper; }
};

// Throws common::InputError (where = "constraint '<name>'") for an empty name or function, a
// NaN or a lower > upper, both bounds infinite, and duplicate names.
void ValidateConstraints(const std::vector<TerminalConstraint>& constraints);

}  // namespace ocp
