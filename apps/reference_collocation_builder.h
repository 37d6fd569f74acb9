// ProblemSpec -> problems::CollocationCase for `dmoc reference` on the files the Pontryagin
// reference cannot answer: constraints, design variables, a free final time, control bounds or a
// final-time cost (NeedsCollocationReference). The independent Radau IIA reference
// (problems/reference/collocation_reference.h) then solves exactly the file's problem, or the
// file is refused (common::InputError naming the file and the entry) where it asks for anything
// the reference does not have:
//   - model: the pendulum and manipulator families of reference_mapper.h, plus at most one
//     torsional spring between the ground and the first link (rest angle 0, no damping);
//   - a design variable only as that spring's stiffness (the file read again with the
//     variable's tangent: it may change that number, by 1 per unit, and nothing else);
//   - terminal constraints: equalities each equal to a * s + b (a != 0) for one entry s of the
//     minimal state (link angles, then angular velocities), all of them or none;
//   - one path constraint equal to a * |(J.fx, J.fy)| + b (a > 0) of the first (ground) joint,
//     bounded above; the reference imposes it at every collocation point (the continuous
//     constraint), not on the file's grid;
//   - control bounds |u_j| <= b, the same b for every input (imposed on u at the collocation
//     points; the file's bounds are on the control's coefficients);
//   - free tf with its bounds and a final-time weight; no integral constraints.
// What each expression is, is decided by evaluating it at random points of every name it may
// use (coordinates, velocities, multipliers, inputs, t, variables) against the candidates.
#pragma once

#include <string>
#include <vector>

#include "apps/loaded_problem.h"
#include "problems/reference/collocation_case.h"

namespace apps {

// One constraint of the file as the reference imposes it: g = a * s + b, s the minimal state's
// entry `index` (terminal) or the first joint's force magnitude (path).
struct CollocationConstraintMap {
  std::string name;
  std::string kind;  // "terminal", "path"
  int index = -1;    // terminal: entry of the minimal state
  double a = 1.0, b = 0.0;
  double lower = 0.0, upper = 0.0;  // the file's bounds on g
};

struct CollocationMapping {
  problems::CollocationCase problem;
  std::vector<CollocationConstraintMap> constraints;  // in file order
  std::string stiffness_variable;  // the variable that is the spring's stiffness (empty: none)
};

// Whether `dmoc reference` needs the collocation reference for this file.
bool NeedsCollocationReference(const ProblemSpec& s);

// Throws common::InputError naming the file and the entry the reference cannot represent.
CollocationMapping BuildCollocationCase(const LoadedProblem& p);

}  // namespace apps
