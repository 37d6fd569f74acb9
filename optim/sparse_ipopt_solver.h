// A SparseNlp solved by IPOPT in full Newton mode (exact Jacobian and Hessian of the
// Lagrangian; MUMPS for the KKT systems): the lifted transcription's solver
// (docs/lifted-transcription.md §3). Beside ipopt_minimizer.cc, which drives IPOPT for a
// ConstrainedProblem with a quasi-Newton Hessian.
#pragma once

#include <chrono>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "optim/sparse_nlp.h"

namespace optim {

struct IpoptSettings {
  double tolerance = 1e-10;         // IPOPT's scaled KKT tolerance `tol`
  double constraint_tolerance = 1e-10;
  int max_iterations = 200;
  // Deadline (steady clock); checked after every iteration (IPOPT 3.11 has no wall-time limit).
  std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max();
  int print_level = 0;
  // IPOPT's bound_relax_factor: every bound (of x and of g) is relaxed by this times
  // max(1, |bound|) in the iteration, so an inequality may end violated by that much; 1e-8 is
  // IPOPT's default.
  double bound_relax_factor = 1e-8;
};

struct IpoptIteration {
  int iteration = 0;
  double objective = 0.0;
  double primal_infeasibility = 0.0;  // max |g| (unscaled)
  double dual_infeasibility = 0.0;    // scaled
  double barrier = 0.0;               // mu
  double step = 0.0;                  // primal step length alpha_pr
  double seconds = 0.0;               // since the start
};

struct IpoptOutcome {
  bool converged = false;      // Solve_Succeeded or Solved_To_Acceptable_Level
  bool time_limit = false;     // stopped at the deadline
  bool iteration_limit = false;
  std::string status;          // IPOPT's return status in words
  Eigen::VectorXd x;           // the last iterate (empty if IPOPT never evaluated)
  Eigen::VectorXd y;           // constraint multipliers (Lagrangian sigma f + y^T g)
  double objective = std::numeric_limits<double>::quiet_NaN();
  int iterations = 0;
  std::vector<IpoptIteration> log;
  double seconds = 0.0;
};

// on_iteration (may be empty) sees every iteration as it ends.
IpoptOutcome SolveWithIpopt(SparseNlp* nlp, const IpoptSettings& settings,
                            const std::function<void(const IpoptIteration&)>& on_iteration);

}  // namespace optim
