// Consistent initial values of the descriptor equations (docs/design.md §2.2, Suh eq. 4.15).
// IDACalcIC handles index 1 only, so the state is made consistent here in three steps:
//  1. positions: q = argmin 1/2 (q - q0)^T M (q - q0) subject to Phi(q) = 0, the held
//     coordinates fixed (Gauss-Newton on the KKT conditions; its fixed point is the exact
//     M-weighted projection because the first-order condition M (q - q0) = -Phi_q^T nu does not
//     involve the constraint curvature);
//  2. velocities: v = argmin 1/2 (v - v0)^T M (v - v0) subject to Phi_q v = 0 (one linear solve);
//  3. accelerations and multipliers from the augmented (saddle-point) system
//        [ M      -Phi_q^T ] [ a      ]   [ f               ]
//        [ Phi_q   0       ] [ lambda ] = [ -(Phi_q v)_q v  ]
//     solved through the Schur complement S = Phi_q M^-1 Phi_q^T.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "dae/descriptor_model.h"
#include "dae/forward_integrator.h"

namespace dae {

struct ConsistencyOptions {
  int max_iterations = 50;
  // |Phi|_inf accepted as satisfied, relative to max(1, |q|_inf).
  double position_tolerance = 1e-13;
  // A coordinate (or velocity) moving by more than this is an inconsistent input (common::InputError).
  double max_correction = 1e-2;
};

// Steps 1-3 above. u is the control value at t (the segment's one-sided value at a breakpoint).
// Throws common::InputError ("initial state: ...") naming the joint that cannot be satisfied, the body
// that would have to move too far, or the joint whose rows become dependent given the held set.
ConsistentState ProjectToConsistentState(const DescriptorModel& model, double t,
                                         const Eigen::VectorXd& q0, const Eigen::VectorXd& v0,
                                         const Eigen::VectorXd& u, const std::vector<int>& held_q,
                                         const std::vector<int>& held_v,
                                         const ConsistencyOptions& options);

// Step 3 alone: a = q'' and lambda at a consistent (q, v). Throws common::InputError naming a joint if
// Phi_q loses full row rank at q.
void SolveAugmentedSystem(const DescriptorModel& model, const Eigen::VectorXd& q,
                          const Eigen::VectorXd& v, const Eigen::VectorXd& u, ModelData* data,
                          Eigen::VectorXd* a, Eigen::VectorXd* lambda);

// The name of the joint owning multiplier row `row` ("joint 'pin'").
std::string JointOfRow(const DescriptorModel& model, int row);

}  // namespace dae
