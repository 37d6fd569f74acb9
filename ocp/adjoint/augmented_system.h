// The multipliers and accelerations of the augmented system (Suh eq. 4.15) at a consistent
// (q, v) and control u:
//
//     [ M      -Phi_q^T ] [ v'     ]   [ f               ]
//     [ Phi_q   0       ] [ lambda ] = [ -(Phi_q v)_q v  ]
//
// through the Schur complement S = Phi_q M^-1 Phi_q^T: dae::AugmentedSolver (S refilled in place
// from a product list, LDL^T analysed once, no allocation per call), with the general sparse
// product as a fallback when that solver reports S singular (SolveGeneral: it returns whatever
// the factorization gives). Called at every quadrature and adjoint residual point, so its cost
// matters: S is never rebuilt by a sparse product on the fast path.
// ocp:: evaluates every lambda-dependent quantity (running cost, adjoint residual, terminal
// conditions) with these multipliers instead of IDAS's: IDAS keeps lambda out of its error test
// and its first tiny steps after a restart see a Newton matrix conditioned like 1/h^2 (GGL) or
// 1/h^3 (index 3), so its lambda can be rough where q and v are accurate. lambda(q, v, u) is as
// smooth and accurate as the error-controlled q and v.
#pragma once

#include <Eigen/Core>
#include <Eigen/SparseCholesky>

#include "dae/augmented_solver.h"
#include "dae/descriptor_model.h"

namespace ocp {

class AugmentedSystem {
 public:
  explicit AugmentedSystem(const dae::DescriptorModel& model);
  // lambda and (when non-null) v' at (q, v, u).
  void Solve(const Eigen::VectorXd& q, const Eigen::VectorXd& v, const Eigen::VectorXd& u,
             Eigen::VectorXd* lambda, Eigen::VectorXd* accel);
  // lambda' along the motion through (q, v, u) with control rate u_dot: central difference of
  // lambda(q, v, u) along (v, v', u_dot) with time step `step` (first derivatives of the model
  // only; error O(step^2)).
  Eigen::VectorXd LambdaRate(const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                             const Eigen::VectorXd& u, const Eigen::VectorXd& u_dot,
                             double step = 1e-5);

 private:
  void SolveGeneral(const Eigen::VectorXd& q, const Eigen::VectorXd& v, const Eigen::VectorXd& u,
                    Eigen::VectorXd* lambda, Eigen::VectorXd* accel);

  const dae::DescriptorModel& model_;
  dae::AugmentedSolver fast_;
  dae::ModelData data_;
  Eigen::VectorXd minv_;
  Eigen::SimplicialLDLT<dae::SparseMatrix> ldlt_;
  bool analyzed_ = false;
};

}  // namespace ocp
