// The constraints of a collocation solve as a solve reports them (SolverSummary::constraints,
// the shooting path's convention), all on the returned control re-simulated by IDAS:
//   terminal  g at the trajectory's last column (tf);
//   path      the largest g over the points of its NLP rows (t0 and every collocation point of
//             the last mesh; the smallest for a lower bound alone), lambda from the augmented
//             system as the shooting path's; grid_points: their number;
//   integral  the rule's quadrature of the integrand over the states at the collocation points;
// and the multipliers of the NLP's rows (IPOPT's y in the Lagrangian J + y^T g, i.e.
// grad J + nu grad g = 0; a path constraint's: the sum of its rows'). The verdict: a solve whose
// NLP converged but whose re-simulated control violates a constraint by more than
// solver.constraint_tolerance is not converged (INFEASIBLE, the message says by how much): the
// mesh is too coarse for the tolerance.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "dae/trajectory.h"
#include "ocp/collocation/collocation_report.h"
#include "ocp/problem/problem.h"
#include "ocp/solver_options.h"
#include "ocp/solver_summary.h"

namespace ocp {
namespace collocation {

// One report per constraint of problem (terminal, path, integral, in the problem's order), for
// the control c whose simulation on the output grid is `outputs`.
std::vector<ConstraintReport> ConstraintReports(const SolverOptions& options,
                                                const Problem& problem,
                                                const CollocationReport& report,
                                                const Eigen::VectorXd& c,
                                                const dae::Trajectory& outputs);

// Sets summary->constraints and max_constraint_violation (the largest distance of a value
// outside its bounds; a value that could not be computed counts as infinite) and the verdict.
void ApplyConstraintVerdict(const SolverOptions& options, std::vector<ConstraintReport> reports,
                            SolverSummary* summary);

}  // namespace collocation
}  // namespace ocp
