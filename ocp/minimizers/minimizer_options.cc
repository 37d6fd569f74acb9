#include "ocp/minimizers/minimizer_options.h"

#include <cmath>

#include "common/reject_option.h"

namespace ocp {

const char* MethodName(Method method) {
  switch (method) {
    case Method::kLbfgs:
      return "lbfgs";
    case Method::kSweep:
      return "sweep";
    case Method::kNewtonCg:
      return "newton-cg";
    case Method::kIpopt:
      return "ipopt";
    case Method::kGradientProjection:
      return "gradient_projection";
  }
  return "unknown";
}

bool ParseMethod(const std::string& name, Method* method) {
  for (Method m : {Method::kLbfgs, Method::kSweep, Method::kNewtonCg, Method::kIpopt,
                   Method::kGradientProjection}) {
    if (name == MethodName(m)) {
      *method = m;
      return true;
    }
  }
  return false;
}

bool IsConstrainedMethod(Method method) {
  return method == Method::kIpopt || method == Method::kGradientProjection;
}

using common::Reject;

bool MinimizerOptions::IsValid(std::string* error) const {
  return Validate("MinimizerOptions", error);
}

bool MinimizerOptions::Validate(const char* owner, std::string* error) const {
  // Comparisons are written so that NaN fails them.
  if (method != Method::kLbfgs && method != Method::kSweep && method != Method::kNewtonCg &&
      !IsConstrainedMethod(method))
    return Reject(error, owner, "method", static_cast<int>(method), "not a Method");
  if (!(max_iterations >= 0)) return Reject(error, owner, "max_iterations", max_iterations, "must be >= 0");
  if (!(max_evaluations >= 1))
    return Reject(error, owner, "max_evaluations", max_evaluations, "must be >= 1");
  if (!(gradient_tolerance >= 0.0))
    return Reject(error, owner, "gradient_tolerance", gradient_tolerance, "must be >= 0");
  if (!(constraint_tolerance > 0.0))
    return Reject(error, owner, "constraint_tolerance", constraint_tolerance, "must be > 0");
  if (!(cost_tolerance >= 0.0))
    return Reject(error, owner, "cost_tolerance", cost_tolerance, "must be >= 0");
  if (!(time_limit_seconds > 0.0))
    return Reject(error, owner, "time_limit_seconds", time_limit_seconds, "must be > 0");
  if (!(lbfgs_memory >= 1 && lbfgs_memory <= 1000))
    return Reject(error, owner, "lbfgs_memory", lbfgs_memory, "must be in [1, 1000]");
  if (!(gauss_newton_interval >= 0))
    return Reject(error, owner, "gauss_newton_interval", gauss_newton_interval,
                  "must be >= 0 (0: off)");
  if (!(line_search_sufficient_decrease > 0.0 && line_search_sufficient_decrease < 0.5))
    return Reject(error, owner, "line_search_sufficient_decrease", line_search_sufficient_decrease,
                  "must be in (0, 0.5)");
  if (!(line_search_curvature > line_search_sufficient_decrease && line_search_curvature < 1.0))
    return Reject(error, owner, "line_search_curvature", line_search_curvature,
                  "must be in (line_search_sufficient_decrease, 1)");
  if (!(line_search_max_evaluations >= 1))
    return Reject(error, owner, "line_search_max_evaluations", line_search_max_evaluations,
                  "must be >= 1");
  if (!(line_search_cost_noise >= 0.0 && line_search_cost_noise < 1.0))
    return Reject(error, owner, "line_search_cost_noise", line_search_cost_noise, "must be in [0, 1)");
  if (!(sweep_relaxation > 0.0 && std::isfinite(sweep_relaxation)))
    return Reject(error, owner, "sweep_relaxation", sweep_relaxation, "must be finite and > 0");
  if (!(sweep_max_halvings >= 0))
    return Reject(error, owner, "sweep_max_halvings", sweep_max_halvings, "must be >= 0");
  if (!(sweep_anderson_memory >= 0 && sweep_anderson_memory <= 100))
    return Reject(error, owner, "sweep_anderson_memory", sweep_anderson_memory, "must be in [0, 100]");
  if (!(newton_cg_max_cg_iterations >= 1))
    return Reject(error, owner, "newton_cg_max_cg_iterations", newton_cg_max_cg_iterations,
                  "must be >= 1");
  if (!(newton_cg_max_forcing > 0.0 && newton_cg_max_forcing < 1.0))
    return Reject(error, owner, "newton_cg_max_forcing", newton_cg_max_forcing, "must be in (0, 1)");
  if (!(newton_cg_difference_step > 0.0 && newton_cg_difference_step <= 0.1))
    return Reject(error, owner, "newton_cg_difference_step", newton_cg_difference_step,
                  "must be in (0, 0.1]");
  return true;
}

}  // namespace ocp
