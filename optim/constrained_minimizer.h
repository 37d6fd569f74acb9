// Two constrained minimisers for a ConstrainedProblem, side by side through the same values and
// gradients (Ceres style: Options in, Summary out):
//
//   kGradientProjection  the seed's generalised steepest descent with constraint correction
//                        (Haug & Arora 1979; docs/mechanism-design.md §1.6): epsilon-active
//                        constraints (of a parametric group only the relative maxima over the
//                        grid), step db = -s P grad psi_0 - N (N^T N)^+ psi_A in the variables
//                        scaled by `scale`, multipliers mu = -(N^T N)^+ N^T grad psi_0; a constraint
//                        with a negative multiplier that is not violated leaves the active set.
//                        The step bound adapts: halved when a trial design cannot be evaluated
//                        or does not decrease the merit psi_0 + R max(0, violation), grown after
//                        a full accepted step.
//   kIpopt               IPOPT (interior point, limited-memory quasi-Newton Hessian) with the
//                        problem's exact gradients; a design that cannot be evaluated is an
//                        evaluation error (IPOPT cuts its step).
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "optim/constrained_problem.h"

namespace optim {

enum class MinimizerMethod { kGradientProjection, kIpopt };

struct MinimizerOptions {
  MinimizerMethod method = MinimizerMethod::kGradientProjection;
  int max_iterations = 500;
  double constraint_tolerance = 1e-8;  // largest violation accepted as feasible
  double step_tolerance = 1e-9;        // on |db| (scaled) relative to 1 + |b| (scaled)
  double optimality_tolerance = 1e-8;  // on |P grad psi_0| (scaled), IPOPT's tol
  // IPOPT: the cost is minimised as psi_0 / cost_scale (obj_scaling_factor), so that its tol
  // is relative to a cost of that size.
  double cost_scale = 1.0;
  // IPOPT: also minimise in the variables b / scale (user scaling, x_scaling = 1 / scale), so
  // that its dual infeasibility is measured in the gradient projection's metric.
  bool ipopt_scale_variables = false;
  // Gradient projection:
  Eigen::VectorXd scale;               // variable scales (empty: 1); the metric is W = diag(1/scale^2)
  double active_epsilon = 1e-4;        // psi_i >= -max(active_epsilon, active_fraction |psi_0|)
  double active_fraction = 0.1;
  double initial_step = 0.1;           // first step bound (scaled)
  double max_step = 1.0;
  double cost_fraction = 0.0;          // > 0: predicted cost decrease at most this fraction of |psi_0|
  bool verbose = false;                // an iteration log on stdout
};

struct ActiveConstraint {
  int index = 0;
  std::string name;
  double value = 0.0;
  double multiplier = 0.0;  // >= 0 at a KKT point for an inequality (cost + mu^T psi stationary)
};

struct MinimizerSummary {
  std::string method;
  bool converged = false;
  std::string stop_reason;
  Eigen::VectorXd b;
  double cost = 0.0;
  Eigen::VectorXd constraint_values;
  Eigen::VectorXd multipliers;   // one per constraint (0 for inactive ones)
  std::vector<ActiveConstraint> active;  // constraints (and bounds: "bound b1") with multipliers
  double max_violation = 0.0;
  double projected_gradient = 0.0;  // |grad psi_0 + N mu| (scaled) at the end (gradient projection)
  int iterations = 0;
  int analyses = 0;
  int adjoint_solves = 0;
  double wall_seconds = 0.0;
};

MinimizerSummary Minimize(ConstrainedProblem* problem, const MinimizerOptions& options);
MinimizerSummary MinimizeGradientProjection(ConstrainedProblem* problem,
                                            const MinimizerOptions& options);
// Throws std::runtime_error when dmoc was built without IPOPT.
MinimizerSummary MinimizeIpopt(ConstrainedProblem* problem, const MinimizerOptions& options);
bool HaveIpopt();

}  // namespace optim
