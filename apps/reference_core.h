// The minimal-coordinate reference solution of a loaded problem (problems/reference/), as a
// run's outputs; shared by `dmoc reference` and the Python module.
#pragma once

#include <string>

#include "apps/loaded_problem.h"
#include "apps/run_outputs.h"

namespace apps {

struct ReferenceOutcome {
  bool ok = false;    // the reference solve converged
  std::string error;  // when !ok: what it said
  SimulationResult simulation;
  RunInfo info;       // command "reference"
};

// With verbose, the reference solver's progress on stdout. Throws common::InputError naming the
// file and element when the problem has no reference model or one it cannot represent.
// Files with constraints, design variables, a free final time, control bounds or a final-time
// cost go to the collocation reference (reference_collocation_builder.h), the others to the
// Pontryagin reference (reference_builder.h).
ReferenceOutcome SolveReferenceLoaded(const LoadedProblem& p, bool verbose);

// The collocation reference's part of SolveReferenceLoaded.
ReferenceOutcome SolveCollocationReferenceLoaded(const LoadedProblem& p, bool verbose);

// Throws what SolveReferenceLoaded would for a file the reference cannot represent, before any
// solve.
void CheckReferenceRepresentable(const LoadedProblem& p);

}  // namespace apps
