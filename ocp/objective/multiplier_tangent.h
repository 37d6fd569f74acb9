// The derivative of the augmented system's multipliers lambda(q, v, u) (augmented_system.h)
// along a direction of the model's data at a fixed point (q, v, u): what a path constraint on
// a reaction force adds to its design gradient beyond the state's variation (the point's adjoint
// sees lambda only through (q, v); docs/free-time-and-codesign.md §6). Differentiating
//
//     [ M   -G^T ] [ v'     ]   [ f            ]
//     [ G    0   ] [ lambda ] = [ -(G v)_q v   ]          (G = Phi_q)
//
// at fixed (q, v, u) gives
//
//     [ M   -G^T ] [ dv'     ]   [ f_p - M_p v' + G_p^T lambda ]
//     [ G    0   ] [ dlambda ] = [ -G_p v' - (G_p v)_q v        ]
//
// with f_p, G_p from dae/model_tangent.h (exact) and (G_p v)_q v, the one second derivative,
// by a central difference of G_p along v (step `step` / max(1, |v|_inf); error O(step^2)).
#pragma once

#include <Eigen/Core>

#include "dae/descriptor_model.h"
#include "dae/model_tangent.h"

namespace ocp {

// dlambda at (q, v) with the augmented system's v' = accel and lambda there.
Eigen::VectorXd MultiplierTangent(const dae::DescriptorModel& model,
                                  const dae::ModelTangent& tangent, const Eigen::VectorXd& q,
                                  const Eigen::VectorXd& v, const Eigen::VectorXd& accel,
                                  const Eigen::VectorXd& lambda, double step = 1e-5);

}  // namespace ocp
