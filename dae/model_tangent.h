// Parameter sensitivities of the descriptor model (docs/free-time-and-codesign.md §2): the exact
// derivative of the model's data along one direction of a parameter vector p (how each number
// depends on p is the caller's business: apps/ differentiates the file's expressions in dual
// mode), and what follows from it:
//
//   F_p  of the forward residual F = [q' - v (+ G^T mu), M v' - G^T lambda - f, Phi (, G v)],
//        F_p = [(G_p)^T mu, M_p v' - (G_p)^T lambda - f_p, Phi_p (, G_p v)],  G = Phi_q;
//   the derivative of the consistent initial state (the M-weighted projections of
//   dae/consistent_state.h differentiated by the implicit function theorem).
//
// Inputs have no numbers (B is constant); gravity enters f as M g.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "dae/descriptor_model.h"
#include "dae/forward_integrator.h"

namespace dae {

struct ModelTangent {
  Eigen::VectorXd mass_diagonal;             // d diag(M) (nq): dm, dm, dI per body
  std::vector<Eigen::VectorXd> constraints;  // d numbers of each constraint element
  std::vector<Eigen::VectorXd> forces;       // d numbers of each force element
  Eigen::Vector2d gravity = Eigen::Vector2d::Zero();
};

// The zero tangent of model (every vector sized).
ModelTangent ZeroTangent(const DescriptorModel& model);

// Phi_p (nlambda) and G_p = d Phi_q / dp (nlambda x nq, dense) at q.
void ConstraintTangent(const DescriptorModel& model, const ModelTangent& tangent,
                       const Eigen::VectorXd& q, Eigen::VectorXd* dphi, Eigen::MatrixXd* dG);

// f_p at (q, v): the force elements' and gravity's.
Eigen::VectorXd ForceTangent(const DescriptorModel& model, const ModelTangent& tangent,
                             const Eigen::VectorXd& q, const Eigen::VectorXd& v);

// F_p in the layout of y ([q, v, lambda] or, with mu non-null, [q, v, lambda, mu]) at the
// forward point (q, v, v' = accel, lambda, mu).
Eigen::VectorXd ResidualTangent(const DescriptorModel& model, const ModelTangent& tangent,
                                const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                                const Eigen::VectorXd& accel, const Eigen::VectorXd& lambda,
                                const Eigen::VectorXd* mu);

// The derivative (dq, dv) of the consistent initial state x0 = ProjectToConsistentState(q_raw,
// v_raw, held_q, held_v) when the model moves along `tangent` and the raw state along
// (dq_raw, dv_raw). The projections' first-order conditions
//     M_F (q_F - q_raw_F) = G_F^T nu,  Phi(q) = 0,      M_F (v_F - v_raw_F) = G_F^T nu_v,  G v = 0
// (F the free entries, held ones fixed) differentiated, with the constraint curvature
// d/dq (G^T nu) where the projection moved the state. Throws common::InputError when the
// linearised system is singular (the held set leaves the constraints unsolvable).
void ConsistentStateTangent(const DescriptorModel& model, const ModelTangent& tangent,
                            const ConsistentState& x0, const Eigen::VectorXd& q_raw,
                            const Eigen::VectorXd& v_raw, const Eigen::VectorXd& dq_raw,
                            const Eigen::VectorXd& dv_raw, const std::vector<int>& held_q,
                            const std::vector<int>& held_v, Eigen::VectorXd* dq,
                            Eigen::VectorXd* dv);

}  // namespace dae
