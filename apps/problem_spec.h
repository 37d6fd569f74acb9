// The contents of a problem file (apps/PROBLEM_FORMAT.md), parsed and validated but not yet
// built into a model: plain data with every expression evaluated, every name checked against
// the names the file defines, and the file path of every entry kept for later messages.
//
// Names: a body `rod` has coordinates rod.x, rod.y, rod.theta and velocities rod.vx, rod.vy,
// rod.omega; a joint `pin` has multipliers pin.<suffix> (revolute: fx, fy), which with
// M q'' - Phi_q^T lambda = f are the force the joint's `other` body exerts on its `body`.
#pragma once

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "apps/expression.h"
#include "dae/descriptor_model.h"
#include "dae/integrator_options.h"
#include "ocp/problem/control_parameterization.h"
#include "ocp/solver_options.h"

namespace apps {

struct BodySpec {
  std::string name;
  std::string path;  // "bodies.rod"
  double mass = 0.0;
  double inertia = 0.0;
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  // centre of mass at t0
  double angle = 0.0;
  Eigen::Vector2d velocity = Eigen::Vector2d::Zero();
  double angular_velocity = 0.0;
};

enum class JointType { kRevolute, kTranslational, kLinear };

struct LinearTerm {
  std::string coordinate;  // "mass1.x"
  double coefficient = 0.0;
};

struct JointSpec {
  std::string name;
  std::string path;
  JointType type = JointType::kRevolute;
  // Revolute and translational: Phi written as (point on body) - (point on other); either may be
  // "ground" (not both). A translational joint's axis belongs to `body`, `other`'s point slides
  // on it, and the relative angle stays at its initial value.
  std::string body;
  std::string other = "ground";
  Eigen::Vector2d point = Eigen::Vector2d::Zero();        // body-fixed, on `body`
  Eigen::Vector2d other_point = Eigen::Vector2d::Zero();  // body-fixed on `other` (or ground)
  Eigen::Vector2d axis = Eigen::Vector2d::UnitX();        // translational: body-fixed on `body`
  // Linear: sum_k coefficient_k * q[coordinate_k] - constant = 0.
  std::vector<LinearTerm> terms;
  double constant = 0.0;
};

enum class ForceType { kSpring, kDamper, kTorsional };

struct ForceSpec {
  std::string name;
  std::string path;
  ForceType type = ForceType::kSpring;
  std::string body;
  std::string other = "ground";
  Eigen::Vector2d point = Eigen::Vector2d::Zero();
  Eigen::Vector2d other_point = Eigen::Vector2d::Zero();
  double stiffness = 0.0;    // spring, torsional
  double damping = 0.0;      // damper, torsional
  double rest_length = 0.0;  // spring
  double rest_angle = 0.0;   // torsional: relative angle theta_body - theta_other at rest
};

struct InputSpec {
  std::string name;
  std::string path;
  dae::InputKind kind = dae::InputKind::kTorque;
  std::string body;
  std::string reaction_body;  // empty: none
};

struct InitialStateSpec {
  // Coordinates and velocities the consistency projection keeps exactly (the others move).
  std::vector<std::string> hold;
  double max_correction = 1e-2;
};

struct ControlSpec {
  ocp::ControlKind kind = ocp::ControlKind::kPiecewiseLinear;
  int intervals = 100;
  // Initial guess as a full coefficient vector (layout of ControlParameterization: c[k*nu + j]),
  // from constants or expressions in t sampled on the grid.
  Eigen::VectorXd initial_coefficients;
  // Box bounds per input, -inf/+inf where unbounded.
  Eigen::VectorXd lower, upper;
};

enum class CostKind { kControl, kReaction, kPosition, kVelocity };

// One cost term: weights * squares of the named quantities against targets. Running terms are
// the r inside J = h + 1/2 * integral r dt; terminal terms are h = 1/2 sum w (x(tf) - target)^2.
struct CostTermSpec {
  std::string path;  // "cost.running.1"
  CostKind kind = CostKind::kControl;
  // kControl: input names; kReaction: joint names; kPosition: coordinate names ("rod.x");
  // kVelocity: velocity names ("rod.omega").
  std::vector<std::string> names;
  // kReaction only: multiplier suffixes to keep ("fx"); empty: all of each joint.
  std::vector<std::string> components;
  std::vector<double> weights;  // one per name
  std::vector<double> targets;  // one per name (kControl, kReaction: 0)
  // The dotted path each weight and target was read from (empty: a default), for the
  // parameter sensitivities (their derivatives are recorded by path).
  std::vector<std::string> weight_paths, target_paths;
};

// A design variable of a control problem (`variables:`, co-design): a name the expressions use
// like a parameter, optimised with the control within [lower, upper]; scale is its typical size.
struct VariableSpec {
  std::string name;
  std::string path;  // "variables.k"
  double start = 0.0;
  double lower = 0.0, upper = 0.0;  // -inf / +inf: unbounded
  double scale = 1.0;
};

// One entry of `constraints:` (constraint_section.cc): lower <= g <= upper, g an expression of
// the final state. Compiled once over the slots [q names, v names, t, constants]: slot k < nq is
// q_k, nq <= k < 2 nq is v_(k - nq), 2 nq is t (= tf), and 2 nq + 1 + i holds constants[i] (the
// parameters the expression uses, by value).
//
// A path constraint (`path:`) is compiled over slots named in slot_names, in the order the
// expression first uses them (coordinates, velocities, multipliers "J.fx", inputs, t; the
// parameters get constant slots after them, with their values in constants); the problem
// builder maps each name to the model's q, v, lambda or u (and rejects unknown multipliers).
struct ConstraintSpec {
  std::string name;
  std::string path;        // "constraints.theta_end"
  std::string kind = "terminal";  // "terminal" | "path"
  std::string expression;  // the text, for messages and outputs
  std::shared_ptr<const CompiledExpression> code;
  std::vector<double> constants;
  std::vector<std::string> constant_names;  // the parameters behind constants, in slot order
  std::vector<std::string> slot_names;  // path: the variable slots, then the constants follow
  int grid = 0;                         // path: grid intervals (0: the control's nodes)
  double aggregate_rho = 0.0;           // path, aggregate: ks: its rho (0: one row per point)
  int windows = 1;                      // path, aggregate: KS rows per bound
  double lower = -INFINITY, upper = INFINITY;  // equal for `equals`
};

// The optimiser's options (ocp/solver_options.h, defaults there) with what the file sets;
// options.integrator holds the integrator settings of every forward and backward solve.
struct SolverSpec {
  ocp::SolverOptions options;
};

struct ProblemSpec {
  std::string file;  // the file as named on the command line (prefix of every message)
  std::string name;
  std::string description;
  std::vector<std::pair<std::string, double>> parameters;  // evaluated, in file order
  Eigen::Vector2d gravity{0.0, -9.81};
  std::vector<BodySpec> bodies;
  std::vector<JointSpec> joints;
  std::vector<ForceSpec> forces;
  std::vector<InputSpec> inputs;
  InitialStateSpec initial_state;
  double t0 = 0.0;
  double tf = 1.0;  // with a free final time: its value in this spec (the start when read)
  // horizon.tf: free (docs/free-time-and-codesign.md §3).
  bool free_final_time = false;
  double tf_lower = 0.0, tf_upper = 0.0;
  std::vector<VariableSpec> variables;
  // The terminal cost term final_time: J += final_time_weight * (tf - t0).
  double final_time_weight = 0.0;
  ControlSpec control;
  std::vector<CostTermSpec> running_cost;
  std::vector<CostTermSpec> terminal_cost;
  std::vector<ConstraintSpec> constraints;  // terminal and path constraints, in file order
  SolverSpec solver;
  std::string reference_model;  // empty: none
  // reference.shooting_intervals (0: the reference's default) and reference.continuation (the
  // scales of the terminal and lambda weights solved in turn; empty: the default ladder).
  int reference_shooting_intervals = 0;
  std::vector<double> reference_continuation;
  // reference.collocation_intervals: the collocation reference's mesh (0: its default).
  int reference_collocation_intervals = 0;
  // Parameters that no expression, range or substitution uses, directly or through a used
  // parameter (a typo, a leftover), in file order; LoadProblem warns about each on stderr.
  std::vector<std::string> unused_parameters;

  // Derived names, in model order.
  std::vector<std::string> CoordinateNames() const;
  std::vector<std::string> VelocityNames() const;
  std::vector<std::string> InputNames() const;
  std::vector<std::string> JointNames() const;
  std::vector<std::string> BodyNames() const;
};

// Suffixes of the coordinates and velocities of a body, in q order.
extern const char* const kCoordinateSuffixes[3];  // "x", "y", "theta"
extern const char* const kVelocitySuffixes[3];    // "vx", "vy", "omega"

}  // namespace apps
