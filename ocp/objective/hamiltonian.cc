#include "ocp/objective/hamiltonian.h"

#include "common/input_error.h"
#include "ocp/adjoint/augmented_system.h"

namespace ocp {

Eigen::VectorXd Hamiltonian(const Problem& problem, const dae::Trajectory& x,
                            const AdjointTrajectory& a) {
  const dae::DescriptorModel& model = *problem.model;
  const int nq = model.nq();
  const Eigen::Index n = static_cast<Eigen::Index>(x.t.size());
  if (a.a.cols() != n || a.a.rows() < 2 * nq)
    throw common::InputError("Hamiltonian", "the adjoint's output grid does not match the trajectory's");
  const CostFunctional cost = problem.MakeCost();
  AugmentedSystem augmented(model);
  Eigen::VectorXd h(n), lambda, accel;
  for (Eigen::Index k = 0; k < n; ++k) {
    const Eigen::VectorXd q = x.q.col(k), v = x.v.col(k), u = x.u.col(k);
    augmented.Solve(q, v, u, &lambda, &accel);
    h[k] = cost.Running(q, v, lambda, u) - a.a.col(k).head(nq).dot(v) -
           a.a.col(k).segment(nq, nq).dot(model.mass_diagonal().cwiseProduct(accel));
  }
  return h;
}

}  // namespace ocp
