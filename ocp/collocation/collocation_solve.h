// The lifted transcription's minimisation (docs/lifted-transcription.md): the problem's control
// coefficients c optimised together with the collocated trajectory by IPOPT in full Newton mode
// (collocation_nlp.h, optim/sparse_ipopt_solver.h), started from the forward simulation of the
// initial c. ocp::Solve calls it for `transcription: collocation` and then simulates the result
// with IDAS like any other solve, so the J a solve reports is the re-simulated one and the NLP's
// own J is in the report.
#pragma once

#include <Eigen/Core>

#include "ocp/adjoint/adjoint_solver.h"
#include "ocp/collocation/collocation_mesh.h"
#include "ocp/collocation/collocation_nlp.h"
#include "ocp/collocation/collocation_report.h"
#include "ocp/problem/problem.h"
#include "ocp/solver_options.h"
#include "ocp/solver_summary.h"

namespace ocp {
namespace collocation {

// *c: the initial coefficients on entry, the solution on return (the last iterate when IPOPT
// stopped early; unchanged when the initial state cannot be simulated or IPOPT never iterated).
// Fills *summary as the shooting minimisers do (termination, iteration log, costs: the NLP's
// J) and *report. The problem's terminal constraints are rows of the NLP (their multipliers in
// the report); free_tf makes tf an unknown (problem.tf its start; report->tf the result), which
// the mesh refinement does not take (common::InputError).
void MinimizeByCollocation(const SolverOptions& options, const Problem& problem, Eigen::VectorXd* c,
                           SolverSummary* summary, CollocationReport* report,
                           FreeFinalTime free_tf = {});

// The costate estimate at the mesh nodes from IPOPT's solution x, y (CollocationReport).
void CostateEstimate(const CollocationNlp& nlp, const Eigen::VectorXd& x, const Eigen::VectorXd& y,
                     CollocationReport* report);

// report->costate_difference against the adjoint of the re-simulated solution (layout
// [a_q, a_v, ...] of ocp/adjoint/adjoint_solver.h), at the mesh nodes on the adjoint's grid.
void CompareCostate(const AdjointTrajectory& adjoint, int nq, CollocationReport* report);

}  // namespace collocation
}  // namespace ocp
