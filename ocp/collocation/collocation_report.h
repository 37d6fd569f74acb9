// What the lifted transcription reports beside the common SolverSummary: the NLP's own J (the
// solve's J is the re-simulated one), its size, the mesh, IPOPT's status, and the costate
// estimate from the multipliers of the collocation equations.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace ocp {
namespace collocation {

struct MeshPass {
  int intervals = 0;           // mesh intervals
  int iterations = 0;          // IPOPT iterations
  double nlp_cost = std::numeric_limits<double>::quiet_NaN();
  // With refinement: J of the pass's control re-simulated by IDAS, and the sum of the
  // interval estimates (mesh_refinement.h) against the measured |nlp_cost - resimulated_cost|.
  double resimulated_cost = std::numeric_limits<double>::quiet_NaN();
  double estimated_error = std::numeric_limits<double>::quiet_NaN();
  std::string status;          // IPOPT's
  double seconds = 0.0;        // IPOPT's wall time
};

struct CollocationReport {
  bool used = false;  // the solve ran the lifted transcription
  double nlp_cost = std::numeric_limits<double>::quiet_NaN();  // J of the NLP at its solution
  std::string status;                                          // IPOPT's
  std::string start;  // where the trajectory unknowns started
  int mesh_intervals = 0;
  long variables = 0, constraints = 0, jacobian_nonzeros = 0, hessian_nonzeros = 0;
  std::vector<MeshPass> passes;  // one per mesh solved, in order
  // Refinement asked for (refinement_tolerance > 0) and whether its tolerance was met.
  bool refined = false;
  bool refinement_met = false;
  std::vector<int> subintervals;  // the last mesh: subintervals per control interval
  // Time split of the whole minimisation (wall): IPOPT over all passes, the rest (initial
  // state, starting simulations, NLP set-up, re-simulations of the refinement checks).
  double ipopt_seconds = 0.0, setup_seconds = 0.0;
  double ipopt_cpu_seconds = 0.0;  // IPOPT's process CPU time over all passes (std::clock)
  // Costate estimate at the mesh nodes t_1..t_K (columns): the multipliers of R_q and R_v of
  // the stage that ends at the node divided by its quadrature weight h b_3, in the sign and
  // layout of the adjoint (a_q, a_v of ocp/adjoint/adjoint_solver.h).
  std::vector<double> node_times;
  Eigen::MatrixXd costate_q, costate_v;  // nq x K
  // max |estimate - a| / max |a| over the nodes on the adjoint's output grid and over both
  // blocks (a_q, a_v), against the adjoint of the re-simulated solution; NaN when not compared.
  double costate_difference = std::numeric_limits<double>::quiet_NaN();
  // tf of the NLP's solution (a free tf's optimum, else the problem's) and the multipliers y of
  // its terminal constraint rows (Lagrangian J + y^T g: the summary's convention).
  double tf = std::numeric_limits<double>::quiet_NaN();
  Eigen::VectorXd terminal_multipliers;
  // Per path constraint the sum of its rows' y (~ the integral of the multiplier density), per
  // integral constraint its row's y.
  Eigen::VectorXd path_multipliers, integral_multipliers;
};

}  // namespace collocation
}  // namespace ocp
