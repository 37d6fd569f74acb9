// An independent reference for constrained control problems in minimal coordinates: Radau IIA
// direct collocation (3 stages, order 5; radau_nlp.h) solved by IPOPT in full Newton mode with
// exact first and second derivatives (nested dual numbers). Shares no code with dae/, ocp/ or
// optim/: the models are problems/minimal's, the problems CollocationCase's.
//
// Handles what the Pontryagin reference (solve_reference.h) does not: hard terminal equalities,
// control bounds, a path constraint on the first joint's reaction force, a free final time (time
// scaling, tf an unknown) and the spring stiffness k as an unknown. On the unconstrained problems
// (SM-1c, PD-2b, MP-3b) it agrees with the Pontryagin reference; tests/problems check both.
//
// Multiplier conventions (IPOPT's Lagrangian J + nu^T g):
//   terminal_multiplier = nu of x(tf) = terminal_state, so dJ*/d terminal_state = -nu;
//   path_multiplier_integral = sum of the path rows' multipliers, the integral of the path
//     constraint's multiplier density mu(t) >= 0 over [0, tf],
//     so dJ*/d force_bound = -path_multiplier_integral;
//   costate p at the mesh nodes: p_i = -sum_j nu_ij over interval i's defect rows, p_N the
//     terminal gradient h_x + nu (Pontryagin's p(tf)); Hamiltonian H = tf_weight + r/2 + p^T F,
//     which the free-tf condition makes 0 and which is constant on an autonomous problem.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "problems/reference/collocation_case.h"

namespace problems {

struct CollocationResult;

enum class CollocationGuess {
  kAuto,          // kStraightLine when the problem has a target, else kFreeMotion
  kFreeMotion,    // the motion with u = 0 (and the start k) over the start tf
  kStraightLine,  // x from x0 to the target (terminal_state, else (theta_target, 0)), u = 0
};

struct CollocationOptions {
  int intervals = 50;          // uniform mesh in tau unless `mesh` is given
  std::vector<double> mesh;    // 0 = tau_0 < ... < tau_N = 1 (optional)
  CollocationGuess guess = CollocationGuess::kAuto;
  const CollocationResult* warm_start = nullptr;  // start from this solution's interpolant
  double tol = 1e-11;                    // IPOPT tol
  double constr_viol_tol = 1e-11;        // IPOPT constr_viol_tol
  int max_iter = 500;
  std::string mu_strategy = "monotone";  // robust on the path-constrained problems
  double nlp_scaling_max_gradient = 100.0;
  std::string linear_solver = "mumps";
  // IPOPT relaxes every bound by this factor (its default 1e-8 leaves the force 2.4e-7 N above
  // 24 N and MP-3c's J 1.5e-8 relative low); 0: the solution meets the bounds exactly.
  double bound_relax_factor = 0.0;
  int print_level = 0;
  std::string derivative_test = "none";  // "second-order": IPOPT checks all derivatives
  int output_points = 101;               // uniform output grid on [0, tf]
  int check_points_per_interval = 20;    // fine grid of the path function's interpolant
};

struct CollocationResult {
  bool converged = false;
  std::string status;  // IPOPT's return status by name
  int iterations = 0;
  double seconds = 0.0;      // wall time of the IPOPT solve
  double cpu_seconds = 0.0;  // process CPU time of the same
  int intervals = 0;

  double J = 0.0, J_running = 0.0, J_terminal = 0.0;  // J_terminal = h(x(tf)) (no tf term)
  double tf = 0.0, k = 0.0;

  // Mesh nodes t_i = tf tau_i with the state, costate, control and Hamiltonian there (the
  // control at t_i > 0 is the previous interval's last collocation value, at 0 extrapolated).
  std::vector<double> node_t;
  Eigen::MatrixXd node_x, node_p, node_u;
  std::vector<double> node_H;

  Eigen::VectorXd terminal_multiplier;  // size nx when the case has terminal equalities
  double path_multiplier_integral = 0.0;
  // With a path constraint: the collocation points, mu(t) = nu / (tf dtau b_k) and the force.
  std::vector<double> path_t, path_mu, path_force;
  double force_max = 0.0, force_max_t = 0.0;  // max |first joint force| on the fine grid
  double control_max = 0.0;             // max_j |u_j| on the collocation points

  // Output grid (CollocationOptions::output_points on [0, tf]).
  std::vector<double> t;
  Eigen::MatrixXd x, u, lambda;  // minimal state, control, descriptor multipliers
  Eigen::VectorXd force;         // |first joint force| at t

  // Interpolants of the solution at physical time t in [0, tf] (clamped).
  Eigen::VectorXd State(double t) const;
  Eigen::VectorXd Control(double t) const;

  std::string BriefReport() const;

  // The raw solution the interpolants use: mesh tau, stage states (nx x (3N + 1)), stage
  // controls (nu x 3N).
  std::vector<double> mesh;
  Eigen::MatrixXd stage_x, stage_u;
};

// Throws common::InputError on invalid data or options; IPOPT failing is a status.
CollocationResult SolveCollocationReference(const CollocationCase& problem,
                                            const CollocationOptions& options = CollocationOptions());

// J of the solution's control (its interpolant: interval i's collocation polynomial on
// [t_i, t_i+1)) re-simulated from x0 by classical RK4 with `substeps` steps per interval, the
// running cost integrated with the state: what the control really costs, independent of the
// collocation's own states and quadrature (the honest J of a direct method). Terminal
// equalities are not imposed: the re-simulated end state is whatever the control reaches.
double ResimulatedCost(const CollocationCase& problem, const CollocationResult& solution,
                       int substeps = 64);

// The catalogue case `id` solved on `intervals` uniform intervals (options otherwise default).
CollocationResult SolveCollocationReference(const std::string& id, int intervals);

}  // namespace problems
