// A free final time under the lifted transcription (docs/lifted-transcription.md §9): the
// problem built at the file's start tf, tf an unknown of the collocation NLP (the mesh fixed in
// s = (t - t0) / (tf - t0)) with its terminal constraints as rows, then the problem rebuilt at
// the optimal tf and the returned control simulated by IDAS like every solve's (J, the outputs,
// the constraints' values are those of the control), with the free-final-time condition from
// the adjoint of the Lagrangian J + nu^T g (nu: the NLP's multipliers). Design variables are not
// transcribed (common::InputError), nor terminal constraints whose expressions use t (their
// explicit dependence on tf would be a second tf-derivative the NLP does not have).
#pragma once

#include <functional>
#include <vector>

#include <Eigen/Core>

#include "ocp/objective/parametric_objective.h"
#include "ocp/solve_parametric.h"
#include "ocp/solver_options.h"
#include "ocp/solver_summary.h"

namespace ocp {
namespace collocation {

// As ocp::SolveParametric (its arguments and outputs) for options.transcription collocation.
void SolveParametricByCollocation(
    const SolverOptions& options, const ProblemFamily& family, const DesignSpace& space,
    double fixed_tf, const Eigen::VectorXd& initial_coefficients,
    const std::function<std::vector<double>(const Problem&)>& output_times,
    SolverSummary* summary, ParametricSolution* out);

}  // namespace collocation
}  // namespace ocp
