// The solve of a problem with design variables or a free final time (co-design,
// docs/free-time-and-codesign.md): ParametricObjective over z = [c, tf, p] minimised on its box
// by options.method (projected L-BFGS: the bounds on c, tf and p are all box bounds) in one
// stage, then the final forward and backward solve of the problem at the optimum on its output
// grid (the times in real time t). No continuation stages: they change the control grid or the
// tolerances of one problem, and here the problem moves with z.
#pragma once

#include <cmath>
#include <functional>
#include <vector>

#include <Eigen/Core>

#include "ocp/objective/parametric_objective.h"
#include "ocp/solution.h"
#include "ocp/solver_options.h"
#include "ocp/solver_summary.h"

namespace ocp {

// The free-final-time condition checked on a result (a free tf only; hamiltonian.h): H from
// the adjoint of the Lagrangian J + sum nu_k g_k (nu: the constraints' multipliers, none
// without constraints) on the output grid.
struct FreeTimeCondition {
  bool computed = false;
  double hamiltonian_tf = NAN;  // H(tf)
  double residual = NAN;        // w + sum nu_k dg_k/dt + H(tf), 0 at an interior optimal tf
  // |residual| (tf - t0) / max(1, |J|): relative to the cost's scale (J per unit time).
  double relative = NAN;
  // max |H(t) - H(tf)| over the output grid, scaled the same way (0 for an exactly constant H).
  double relative_spread = NAN;
};

struct ParametricSolution {
  Solution solution;            // of the problem at the optimum (gradient: dJ/dc)
  Problem problem;              // that problem
  Eigen::VectorXd z;            // [c, tf, p]
  double tf = 0.0;
  Eigen::VectorXd variables;
  Eigen::VectorXd gradient;     // dJ/dz at z
  FreeTimeCondition free_time;
};

// The condition from H on the output grid (hamiltonian.h), the explicit dg_k/dt and the
// multipliers at tf (nu_dgdt = sum nu_k dg_k/dt), J and the horizon.
FreeTimeCondition MakeFreeTimeCondition(const Eigen::VectorXd& hamiltonian, double nu_dgdt,
                                        double final_time_weight, double cost, double horizon);

// initial_coefficients: the control to start from (empty: the problem's initial guess at the
// start). output_times: the output grid of a problem. A constrained method (ipopt,
// gradient_projection) solves it with its terminal constraints (constrained_parametric_solve.h);
// lbfgs without constraints. Throws common::InputError for invalid options (another method,
// lbfgs with constraints) or a family that refuses the start.
void SolveParametric(const SolverOptions& options, const ProblemFamily& family,
                     const DesignSpace& space, double fixed_tf,
                     const Eigen::VectorXd& initial_coefficients,
                     const std::function<std::vector<double>(const Problem&)>& output_times,
                     SolverSummary* summary, ParametricSolution* out);

}  // namespace ocp
