// The derivative of an optimal control problem along one direction of its parameters p
// (docs/free-time-and-codesign.md §2): of the model's data, of the initial state as the file
// gives it (before the consistency projection) and of the cost terms' weights and targets.
// Whoever builds the problem from p builds these too (apps/: the file's expressions in dual mode).
#pragma once

#include <functional>
#include <vector>

#include <Eigen/Core>

#include "dae/model_tangent.h"
#include "ocp/problem/constraint_terms.h"
#include "ocp/problem/cost_terms.h"
#include "ocp/problem/problem.h"

namespace ocp {

struct CostTermTangent {
  Eigen::VectorXd weights;  // d weights (empty: 0)
  Eigen::VectorXd targets;  // d targets (empty: 0)
};

// The explicit derivative of a terminal constraint (constraint_terms.h) along the direction, at
// a fixed end state: of its function g (through the parameters or the t it uses) and of its
// bounds. The state's own variation is the adjoint's (docs/free-time-and-codesign.md §5).
struct TerminalConstraintTangent {
  std::function<double(const Eigen::VectorXd& q, const Eigen::VectorXd& v)> g;  // null: 0
  double lower = 0.0, upper = 0.0;
};

// The explicit derivative of a path or integral constraint (constraint_terms.h) along the
// direction at a fixed point (t, q, v, lambda, u) of the motion: of its function (through the
// parameters it uses; the multipliers' own dependence on the model is the caller's,
// multiplier_tangent.h) and of its bounds.
struct PointConstraintTangent {
  PointPartial g;  // null: 0
  double lower = 0.0, upper = 0.0;
};

struct ProblemTangent {
  dae::ModelTangent model;
  Eigen::VectorXd q0, v0;  // d of Problem::InitialPositions() / InitialVelocities()
  std::vector<CostTermTangent> running, terminal;  // one per term of the problem (empty: all 0)
  // One per Problem::terminal_constraints entry (empty: all 0).
  std::vector<TerminalConstraintTangent> terminal_constraints;
  // One per Problem::path_constraints / integral_constraints entry (empty: all 0).
  std::vector<PointConstraintTangent> path_constraints, integral_constraints;
};

// The tangent without its cost terms' parts: what a constraint functional's adjoint sees (its
// own explicit derivatives are terminal_constraints, added by the caller).
ProblemTangent WithoutCostTangent(const ProblemTangent& tangent);

// The zero tangent of problem (every vector sized).
ProblemTangent ZeroProblemTangent(const Problem& problem);

// Throws common::InputError when the tangent's sizes do not match the problem.
void CheckTangent(const Problem& problem, const ProblemTangent& tangent);

// The explicit derivative of g = r / 2 (running terms) at (q, v, lambda, u) and of h (terminal
// terms) at (q, v) along the tangent's weights and targets: for a term
// 1/2 sum w_i (x_i - target_i)^2 it is sum 1/2 dw_i (x_i - target_i)^2 - w_i (x_i - target_i) dtarget_i.
double RunningCostTangent(const Problem& problem, const ProblemTangent& tangent,
                          const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                          const Eigen::VectorXd& lambda, const Eigen::VectorXd& u);
double TerminalCostTangent(const Problem& problem, const ProblemTangent& tangent,
                           const Eigen::VectorXd& q, const Eigen::VectorXd& v);
// Whether any running term's weight or target moves (then the adjoint integrates g_p).
bool HasRunningCostTangent(const ProblemTangent& tangent);

}  // namespace ocp
