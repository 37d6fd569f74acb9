// Checks of the collocation baseline that need no reference solution, run by
// `collocation_baseline --self-check`:
//   - the minimal models satisfy the catalogue's descriptor equations: with lambda from the
//     model, the rotational equations (the ones not used to define lambda) hold to rounding,
//     I th'' + l sin(th) lambda1 - l cos(th) lambda2 = u (PD), and both link equations (MP);
//   - the NLP's gradient, constraint Jacobian and Lagrangian Hessian (with its sparsity pattern)
//     agree with central differences at a perturbed point with random multipliers.
#ifndef DMOC_BENCH_BASELINES_SELF_CHECK_H_
#define DMOC_BENCH_BASELINES_SELF_CHECK_H_

#include <string>

namespace baselines {

struct SelfCheckResult {
  double descriptor_residual = 0.0;  // max |rotational residual| over random states, N m
  double gradient_error = 0.0;       // max relative error of grad(sigma f + y.g)
  double jacobian_error = 0.0;       // max relative error of the constraint Jacobian
  double hessian_error = 0.0;        // max relative error of the Lagrangian Hessian
  bool passed = false;
};

// id: "pd-2b" | "mp-3b"; N intervals (small: the Hessian is checked densely).
SelfCheckResult SelfCheck(const std::string& id, int N);

}  // namespace baselines

#endif  // DMOC_BENCH_BASELINES_SELF_CHECK_H_
