// The one place dmoc reaches inside SUNDIALS' KLU linear solver (SUNLinSol_KLU).
//
// While the forward solve records for the adjoint, every Newton-matrix update must be factored
// afresh (klu_factor, partial pivoting) on the symbolic analysis of the first one (the pattern
// never changes): SUNDIALS' own setup calls klu_refactor after the first factorization, which
// reuses the pivot order of the last klu_factor, a history that IDAS's re-integration between
// adjoint checkpoints does not share. The re-integration then takes other steps than the
// recorded ones and overruns its per-checkpoint storage (a crash in IDASolveB). The public
// alternative, SUNLinSol_KLUReInit before every setup, re-runs the symbolic analysis (COLAMD)
// each time (14 % of a PD-2b gradient). SUNDIALS offers no option for it, so the fresh setup is
// written against the solver's content struct (SUNLinearSolverContent_KLU), whose layout is
// checked for the SUNDIALS versions in klu_adapter.cc.
#pragma once

#include <sundials/sundials_linearsolver.h>

namespace dae {

// Switches ls, a solver made by SUNLinSol_KLU, between SUNDIALS' own setup (klu_refactor after
// the first factorization) and a fresh numeric factorization at every setup. The factors are
// then a function of the matrix alone. Only the numerics of this solver object change.
void SetKluFreshFactorization(SUNLinearSolver ls, bool fresh);

}  // namespace dae
