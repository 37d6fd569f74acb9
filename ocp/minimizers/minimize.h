// The one entry point of the optimisers: minimise J(c) over the box of the objective's bounds,
// starting from *c (projected onto the bounds), with the method of options.method:
//   kLbfgs    projected L-BFGS in the G metric, strong Wolfe line search   (lbfgs.h)
//   kSweep    Suh's relaxed forward-backward sweep                        (sweep.h)
//   kNewtonCg truncated Newton, trust region, G^-1-preconditioned CG      (newton_cg.h)
// On return *c is the best accepted point and *summary says how the solve ended.
// Invalid options, a c of the wrong size or inconsistent bounds throw common::InputError;
// everything that happens during the solve (non-convergence, failed evaluations, time limit)
// is reported in the summary, never thrown.
#pragma once

#include <Eigen/Core>

#include "ocp/objective/objective.h"
#include "ocp/minimizers/minimizer_options.h"
#include "ocp/solver_summary.h"

namespace ocp {

void Minimize(const MinimizerOptions& options, Objective* objective, Eigen::VectorXd* c,
              SolverSummary* summary);

}  // namespace ocp
