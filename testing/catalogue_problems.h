// The optimal control problems of the catalogue (docs/catalogue.md) built in code, on the
// models of testing/catalogue_models.h: for tests, benchmarks and examples (the problem files under
// problems/ say the same in YAML).
//
//   SM-1a, SM-1b, SM-1c   two sliding masses (Suh 5.1), initial guess u = 10 (Suh's)
//   PD-2a, PD-2b          pendulum (Suh 5.2), theta and theta' given at t0 (held)
//   MP-3a, MP-3b          two-link manipulator (Suh 5.3)
//   CH-<n>                n-link chain (scaling benchmark), e.g. "CH-8"
//
// Costs as docs/catalogue.md: J = h + 1/2 integral r dt with r and h of the tables there.
#pragma once

#include <string>
#include <vector>

#include "ocp/problem/control_parameterization.h"
#include "ocp/problem/problem.h"

namespace ocp {

// The ids above (CH with n = 2, 4, 8, 16, 32, 64).
std::vector<std::string> CatalogueProblemIds();

// Builds the problem `id` with the given control parameterisation. Throws common::InputError for
// an unknown id.
Problem MakeCatalogueProblem(const std::string& id,
                             ControlKind kind = ControlKind::kPiecewiseLinear,
                             int intervals = 100);

// The reference optimum J* of docs/catalogue.md (§6, minimal-coordinate Pontryagin
// solutions, continuous controls), or NaN where the catalogue gives none (CH).
double CatalogueReferenceCost(const std::string& id);

}  // namespace ocp
