// The solve of a problem with design variables or a free final time (co-design,
// docs/free-time-and-codesign.md): ParametricObjective over z = [c, tf, p] minimised on its box
// by options.method (projected L-BFGS: the bounds on c, tf and p are all box bounds) in one
// stage, then the final forward and backward solve of the problem at the optimum on its output
// grid (the times in real time t). No continuation stages: they change the control grid or the
// tolerances of one problem, and here the problem moves with z.
#pragma once

#include <functional>
#include <vector>

#include <Eigen/Core>

#include "ocp/objective/parametric_objective.h"
#include "ocp/solution.h"
#include "ocp/solver_options.h"
#include "ocp/solver_summary.h"

namespace ocp {

struct ParametricSolution {
  Solution solution;            // of the problem at the optimum (gradient: dJ/dc)
  Problem problem;              // that problem
  Eigen::VectorXd z;            // [c, tf, p]
  double tf = 0.0;
  Eigen::VectorXd variables;
  Eigen::VectorXd gradient;     // dJ/dz at z
};

// initial_coefficients: the control to start from (empty: the problem's initial guess at the
// start). output_times: the output grid of a problem. Throws common::InputError for invalid
// options (a method other than L-BFGS) or a family that refuses the start.
void SolveParametric(const SolverOptions& options, const ProblemFamily& family,
                     const DesignSpace& space, double fixed_tf,
                     const Eigen::VectorXd& initial_coefficients,
                     const std::function<std::vector<double>(const Problem&)>& output_times,
                     SolverSummary* summary, ParametricSolution* out);

}  // namespace ocp
