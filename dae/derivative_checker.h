// Checks analytic derivatives against numerical ones, for a whole DescriptorModel or one element.
// Numerical derivatives are central differences with one Richardson extrapolation,
//   D = (4 D(h/2) - D(h)) / 3,  D(h) = (F(x + h e_j) - F(x - h e_j)) / (2 h),
//   h = step max(1, |x_j|),
// whose truncation error is O(h^4): with the default step 1e-3 both it and the rounding error
// (about 1e-13 |F|) are far below the 1e-7 a sign or factor mistake would show.
//
// The error of an entry is |analytic - numeric| / max(floor, |analytic|, |numeric|): relative for
// entries of magnitude above `floor`, absolute below (so that structurally zero entries, whose
// numerical value is pure rounding, cannot dominate). Each block reports its worst entry; `log`
// is a table naming block, entry (with coordinate/multiplier names for a model) and both values.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "dae/constraint.h"
#include "dae/descriptor_model.h"
#include "dae/force_element.h"

namespace dae {

struct DerivativeCheckOptions {
  double step = 1e-3;   // relative finite-difference step
  double floor = 1.0;   // magnitude below which errors are absolute
};

struct BlockCheck {
  std::string block;      // "phi_q", "f_v", "hess[1]", ...
  double max_error = 0.0;
  int row = -1, col = -1;  // worst entry (-1 for an empty block)
  std::string row_name, col_name;
  double analytic = 0.0, numeric = 0.0;
};

struct DerivativeCheckResult {
  double max_error = 0.0;  // over all blocks
  std::vector<BlockCheck> blocks;
  std::string log;
  const BlockCheck* worst() const;  // null if there are no blocks
};

// Model blocks at (q, v, lambda, u): phi_q, phiT_lambda_q (d/dq of Phi_q^T lambda), phi_q_v_q
// (d/dq of Phi_q v), f_q, f_v and B = f_u. The model must be finalized.
DerivativeCheckResult CheckModelDerivatives(const DescriptorModel& model, const Eigen::VectorXd& q,
                                            const Eigen::VectorXd& v,
                                            const Eigen::VectorXd& lambda,
                                            const Eigen::VectorXd& u,
                                            const DerivativeCheckOptions& options = {});

// Element blocks on local coordinates: jac (d phi/dq), hess[i] (d jac row i / dq) and the
// symmetry of each hess[i] ("hess[i] symmetry", analytic vs its transpose).
DerivativeCheckResult CheckConstraintDerivatives(const Constraint& constraint,
                                                 const Eigen::VectorXd& ql,
                                                 const DerivativeCheckOptions& options = {});

// d_dq and d_dv of a force element; for PotentialEnergy also "-dV/dq at v = 0" (the force of a
// conservative element at rest is minus the gradient of its potential; for dampers both are 0).
DerivativeCheckResult CheckForceDerivatives(const ForceElement& force, const Eigen::VectorXd& ql,
                                            const Eigen::VectorXd& vl,
                                            const DerivativeCheckOptions& options = {});

}  // namespace dae
