// Multiple shooting with Newton for the Pontryagin boundary value problem of a PontryaginSystem:
//
//   nodes t_k = k tf / K (k = 0..K), unknowns s_k = y(t_k) = [x_k, p_k] for k = 0..K-1,
//   R = [ x_0 - x0;                                 (nx)
//         Y(t_{k+1}; t_k, s_k) - s_{k+1}, k < K-1;  (2 nx each)
//         p(tf) - h_x(x(tf)) from Y(tf; t_{K-1}, s_{K-1}) ]   (nx, transversality)
//
// The Jacobian has the interval sensitivities Phi_k = dY/ds_k (CVODES) on its block diagonal,
// -I beside them, and [-h_xx, I] Phi_{K-1} in the last rows; it is factored densely (at most a
// few hundred unknowns here). Steps are damped by backtracking on |R|^2 (Armijo); a trial
// point where the integration fails counts as a rejected step.
//
// Convergence: every residual component |R_i| <= residual_tol * (1 + |s_i|), s_i the node value
// it compares against (so 1e-10 means 1e-10 absolute on O(1) quantities, relative on large
// costates).
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "problems/reference/pontryagin_integrator.h"
#include "problems/reference/pontryagin_system.h"

namespace problems {

struct ShootingOptions {
  int intervals = 10;  // K
  double residual_tol = 1e-10;
  int max_iterations = 40;
  double min_step = 1.0 / 4096.0;  // smallest damping factor before giving up
  // Give up after stall_iterations consecutive steps damped below stall_step.
  double stall_step = 1.0 / 16.0;
  int stall_iterations = 4;
  PontryaginIntegratorOptions integrator;
  bool verbose = false;  // one line per Newton iteration on stdout
};

struct ShootingIteration {
  int iteration = 0;
  double residual = 0.0;  // max scaled residual before the step
  double step = 0.0;      // accepted damping factor
  double seconds = 0.0;
};

struct ShootingResult {
  bool converged = false;
  std::string message;
  Eigen::MatrixXd nodes;  // 2 nx x K: s_k
  double residual = 0.0;  // max scaled residual at the returned nodes
  double residual_abs = 0.0;  // max absolute residual
  int iterations = 0;
  std::vector<ShootingIteration> log;
};

// nodes_guess: 2 nx x K. integrator may be shared between calls (it accumulates statistics).
ShootingResult SolveMultipleShooting(const PontryaginSystem& system, PontryaginIntegrator* integrator,
                                     const Eigen::VectorXd& x0, double tf,
                                     const Eigen::MatrixXd& nodes_guess,
                                     const ShootingOptions& options);

}  // namespace problems
