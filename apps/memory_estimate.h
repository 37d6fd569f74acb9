// How much memory a solve of a problem needs, estimated from the model's size and the control
// grid before anything is allocated, and the limit above which dmoc refuses the problem up
// front (README "Limits"): an interval count such as 1e7 would otherwise run for minutes and end
// in std::bad_alloc.
#pragma once

#include <cstdint>
#include <string>

#include "dae/integrator_options.h"
#include "ocp/problem/control_parameterization.h"
#include "ocp/solver_options.h"

namespace apps {

struct SolveSize {
  int nq = 0;       // coordinates (3 per body)
  int nlambda = 0;  // multipliers
  int nu = 0;       // inputs
  ocp::ControlKind kind = ocp::ControlKind::kPiecewiseConstant;
  int intervals = 1;
  ocp::SolverOptions options;  // checkpoint storage, restarts, L-BFGS memory
};

// The dominant allocations of a solve, in bytes: per integrator segment (IDAS memory, its
// adjoint checkpoint storage of checkpoint_steps + 1 points, the backward problem), per output
// time (the recorded trajectories) and per control coefficient (the optimiser's vectors). Within
// a factor of 2 of the peak resident size measured on PD-2b (docs/limits.md).
double EstimateSolveBytes(const SolveSize& size);

// The limit: 8 GiB, or DMOC_MEMORY_LIMIT_GB from the environment when it is a positive number.
double MemoryLimitBytes();

// "12.3 GiB", "850 MiB".
std::string FormatBytes(double bytes);

// Empty when the estimate is within the limit, else the reason to refuse: the estimate, its
// largest part and the limit.
std::string MemoryRefusal(const SolveSize& size);

}  // namespace apps
