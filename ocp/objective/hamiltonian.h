// The Hamiltonian along a solution, for the free-final-time condition
// (docs/free-time-and-codesign.md §3, §5): with the costate p = -F_y'^T a of the adjoint a
// (docs/design.md §4.1), H = g + p^T x' is
//
//     H(t) = g - a_q^T v - a_v^T M v'
//
// (q' = v, v' and lambda from the augmented system at (q, v, u)). For J = w (tf - t0) + h +
// integral g dt subject to terminal constraints g_k = bound, with a the adjoint of the
// Lagrangian J + sum nu_k g_k (OcpObjective::LagrangianAdjoint), an optimal interior tf has
// w + sum nu_k dg_k/dt + H(tf) = 0; on an autonomous problem H is constant along the optimum.
#pragma once

#include <Eigen/Core>

#include "dae/trajectory.h"
#include "ocp/adjoint/adjoint_solver.h"
#include "ocp/problem/problem.h"

namespace ocp {

// H at every output time of x (the adjoint on the same times). Throws common::InputError when
// the sizes do not match.
Eigen::VectorXd Hamiltonian(const Problem& problem, const dae::Trajectory& x,
                            const AdjointTrajectory& a);

}  // namespace ocp
