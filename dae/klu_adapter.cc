#include "dae/klu_adapter.h"

#include <sundials/sundials_config.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunmatrix/sunmatrix_sparse.h>

// FreshKluSetup reads and writes the fields first_factorize, symbolic, numeric, common and
// last_flag of SUNLinearSolverContent_KLU, as SUNDIALS 6 lays them out (sunlinsol_klu.h).
// Another major version may move or rename them: check that header before widening the range.
#if !defined(SUNDIALS_VERSION_MAJOR) || SUNDIALS_VERSION_MAJOR != 6
#error "dae/klu_adapter.cc is written against SUNDIALS 6's SUNLinearSolverContent_KLU"
#endif

namespace dae {
namespace {

int FreshKluSetup(SUNLinearSolver ls, SUNMatrix a) {
  auto* c = static_cast<SUNLinearSolverContent_KLU>(ls->content);
  // The first factorization (and the symbolic analysis) as SUNDIALS does it.
  if (c->first_factorize || !c->symbolic) return SUNLinSolSetup_KLU(ls, a);
  if (c->numeric) sun_klu_free_numeric(&c->numeric, &c->common);
  c->numeric = sun_klu_factor(SM_INDEXPTRS_S(a), SM_INDEXVALS_S(a), SM_DATA_S(a), c->symbolic,
                              &c->common);
  c->last_flag = c->numeric ? SUNLS_SUCCESS : SUNLS_PACKAGE_FAIL_UNREC;
  return c->last_flag;
}

}  // namespace

void SetKluFreshFactorization(SUNLinearSolver ls, bool fresh) {
  // The solver's ops table is its own (SUNLinSolNewEmpty allocates one per solver).
  ls->ops->setup = fresh ? &FreshKluSetup : &SUNLinSolSetup_KLU;
}

}  // namespace dae
