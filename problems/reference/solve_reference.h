// The independent reference solution of a catalogue problem: Pontryagin's first-order
// conditions in minimal coordinates (pontryagin_system.h) solved by multiple shooting with
// Newton and CVODES sensitivities (multiple_shooting.h), then mapped to the descriptor
// quantities on a user time grid. Shares no code with dae/ or ocp/.
//
// Problems with a terminal penalty are reached by continuation in one scale s in (0, 1] that
// multiplies the terminal weights alpha, beta and (by default) the lambda weight, starting from a
// straight-line guess toward the target; each solve starts from the previous extremal, and a failed
// step is retried with s halfway (geometrically) to the last success. For MP-3b this reaches the
// extremal of docs/catalogue.md §6 (J* = 92.147570313, the one a gradient method from u = 0 finds);
// from the free swing (u = 0) the same continuation runs into a fold near s = 0.035 (the branch of
// extremals that end hanging turns back), which is why the free motion is not the default guess
// there.
//
// Output convention: lambda as in the descriptor model (force body j exerts on body i,
// M q'' - Phi_q^T lambda = f); see each minimal model's header for the vector order.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "problems/reference/multiple_shooting.h"
#include "problems/reference/reference_problem.h"

namespace problems {

enum class InitialGuess {
  kAuto,          // kStraightLine for problems with a terminal penalty, else kFreeMotion
  kFreeMotion,    // nodes on the motion with u = 0, costate 0
  kStraightLine,  // nodes on the line from x0 to (theta_target, 0) in tf, costate 0
};

struct ReferenceOptions {
  ShootingOptions shooting;  // intervals, residual tolerance, CVODES tolerances
  // Continuation scales solved in turn (each in (0, 1], increasing, last = 1). Empty: the
  // ladder 0.1, 0.3, 0.6, 1 when the problem has a terminal penalty, else one solve.
  std::vector<double> continuation;
  // Scale the lambda weight with the terminal weights (else it stays at its full value and the
  // ladder starts from an extremal that must first be found from the free motion).
  bool continue_lambda_weight = true;
  InitialGuess initial_guess = InitialGuess::kAuto;
  // Warm start: shooting nodes [x; p] (2 nx x shooting.intervals), e.g. ReferenceSolution::nodes
  // of a nearby problem. When given, the continuation ladder defaults to the single scale 1.
  Eigen::MatrixXd initial_nodes;
  int max_continuation_refinements = 12;  // retries with a smaller scale increment
  // Intermediate continuation steps (scale < 1) are solved to this residual and with CVODES
  // rtol = atol = at least intermediate_rtol; only the final solve uses `shooting` as given.
  double intermediate_residual_tol = 1e-6;
  double intermediate_rtol = 1e-9;
  // Output grid; empty means 101 uniform points on [0, tf].
  std::vector<double> output_times;
  bool verbose = false;
};

enum class ReferenceStatus { kConverged, kNotConverged };

struct ReferenceSolution {
  ReferenceStatus status = ReferenceStatus::kNotConverged;
  std::string message;
  double J = 0.0;           // h + 1/2 int r dt
  double J_running = 0.0;   // 1/2 int r dt
  double J_terminal = 0.0;  // h(x(tf))

  std::vector<double> t;  // output grid
  Eigen::MatrixXd u;       // nu x nt
  Eigen::MatrixXd x;       // nx x nt, minimal state
  Eigen::MatrixXd p;       // nx x nt, costate
  Eigen::MatrixXd q;       // nq x nt, descriptor positions
  Eigen::MatrixXd v;       // nq x nt, descriptor velocities
  Eigen::MatrixXd lambda;  // nlambda x nt, descriptor multipliers

  Eigen::MatrixXd nodes;  // converged shooting nodes [x; p], 2 nx x K

  // Statistics.
  double residual = 0.0;      // final max scaled boundary residual (multiple_shooting.h)
  double residual_abs = 0.0;  // final max absolute residual
  int newton_iterations = 0;  // over all continuation steps
  int continuation_steps = 0; // boundary value solves that converged
  std::vector<double> continuation_scales;  // the scales solved, in order
  PontryaginIntegratorStats integrator;
  double wall_seconds = 0.0;

  std::string BriefReport() const;
};

// Throws common::InputError on invalid problem data or options; non-convergence is a status (the
// fields then describe the last Newton iterate of the failed continuation step).
ReferenceSolution SolveReference(const ReferenceProblem& problem,
                                 const ReferenceOptions& options = ReferenceOptions());

}  // namespace problems
