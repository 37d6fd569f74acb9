// What a constrained solve (constrained_solve.h, constrained_parametric_solve.h) concludes
// after its constrained minimiser stopped (docs/constrained-control.md §3): our own
// first-order test and feasibility decide, not the minimiser's status, and the constraints are
// reported with their multipliers.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "ocp/objective/constrained_ocp.h"
#include "ocp/problem/problem.h"
#include "ocp/solver_options.h"
#include "ocp/solver_summary.h"
#include "optim/constrained_minimizer.h"

namespace ocp {

// Throws common::InputError for invalid options, a method that is not a constrained minimiser
// and ipopt in a build without IPOPT.
void CheckConstrainedOptions(const SolverOptions& options);

// The minimiser's options from the solver's (method, iterations, tolerances, log); the caller
// sets the variables' scales and cost scale.
optim::MinimizerOptions ConstrainedMinimizerOptions(const SolverOptions& options);

// The first-order optimality of the returned point in the variables' metric, whatever the
// minimiser's own test: r = g_F + N_F^T mu with the least-squares multipliers mu of the
// equalities and the active inequality rows (F: the variables not at a bound), measured as the
// relative stationarity norm of ocp::MinimizerOptions::gradient_tolerance,
// ||G^-1 r||_G / max(1, |J|). One Gradients call (a forward and 1 + m backward solves).
struct Kkt {
  double relative_norm = NAN;
  Eigen::VectorXd multipliers;  // one per row (0 for inactive rows)
  std::string error;
};
Kkt Stationarity(ConstrainedOcp* p, const optim::MinimizerSummary& s);

// kEvaluationFailure without a point; kInfeasible above constraint_tolerance; kConverged when
// the stationarity norm is within gradient_tolerance; else kNoConvergence.
TerminationType ConstrainedTermination(const optim::MinimizerSummary& s, const Kkt& kkt,
                                       const SolverOptions& options);

// The summary's fields from the minimiser's result and the verdict (not its constraints, the
// iteration record or the times).
void FillConstrainedSummary(const SolverOptions& options, const ConstrainedOcp& p,
                            const optim::MinimizerSummary& s, const Kkt& kkt,
                            SolverSummary* summary);

// The returned point as the solve's one iteration record (the minimiser's iterations are its
// own: IPOPT's, the gradient projection's).
IterationRecord LastIteration(const optim::MinimizerSummary& s, const SolverSummary& summary);

// One report per constraint of problem: its value at the final solve, its bounds, the
// multiplier of its functional (the rows' multipliers with their signs: psi_r = sign_r (g -
// bound_r)); active: an equality or a row the minimiser counts as active. g: the functionals'
// values (terminal ones, then path points, then integrals), point_constraint[i] the path
// constraint of point i. A path constraint's value is its largest grid value (the smallest with
// a lower bound alone), its multiplier the sum of its points'.
std::vector<ConstraintReport> ConstraintReports(const Problem& problem, const ConstrainedOcp& p,
                                                const optim::MinimizerSummary& s, const Kkt& kkt,
                                                const Eigen::VectorXd& g,
                                                const std::vector<int>& point_constraint = {});

}  // namespace ocp
