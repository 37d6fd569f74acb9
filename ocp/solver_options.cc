#include "ocp/solver_options.h"

#include <cmath>
#include <sstream>

namespace ocp {

const char* MethodName(Method method) {
  switch (method) {
    case Method::kLbfgs:
      return "lbfgs";
    case Method::kSweep:
      return "sweep";
    case Method::kNewtonCg:
      return "newton-cg";
  }
  return "unknown";
}

bool ParseMethod(const std::string& name, Method* method) {
  for (Method m : {Method::kLbfgs, Method::kSweep, Method::kNewtonCg}) {
    if (name == MethodName(m)) {
      *method = m;
      return true;
    }
  }
  return false;
}

namespace {

// Writes "name = value: requirement" and returns false, so each check is one line below.
template <typename T>
bool Reject(std::string* error, const char* name, T value, const char* requirement) {
  if (error) {
    std::ostringstream s;
    s << "SolverOptions." << name << " = " << value << ": " << requirement;
    *error = s.str();
  }
  return false;
}

}  // namespace

bool SolverOptions::IsValid(std::string* error) const {
  // Comparisons are written so that NaN fails them.
  if (method != Method::kLbfgs && method != Method::kSweep && method != Method::kNewtonCg)
    return Reject(error, "method", static_cast<int>(method), "not a Method");
  if (!(max_iterations >= 0)) return Reject(error, "max_iterations", max_iterations, "must be >= 0");
  if (!(max_evaluations >= 1))
    return Reject(error, "max_evaluations", max_evaluations, "must be >= 1");
  if (!(gradient_tolerance >= 0.0))
    return Reject(error, "gradient_tolerance", gradient_tolerance, "must be >= 0");
  if (!(cost_tolerance >= 0.0))
    return Reject(error, "cost_tolerance", cost_tolerance, "must be >= 0");
  if (!(time_limit_seconds > 0.0))
    return Reject(error, "time_limit_seconds", time_limit_seconds, "must be > 0");
  if (!(lbfgs_memory >= 1 && lbfgs_memory <= 1000))
    return Reject(error, "lbfgs_memory", lbfgs_memory, "must be in [1, 1000]");
  if (!(gauss_newton_interval >= 0))
    return Reject(error, "gauss_newton_interval", gauss_newton_interval,
                  "must be >= 0 (0: off)");
  if (!(line_search_sufficient_decrease > 0.0 && line_search_sufficient_decrease < 0.5))
    return Reject(error, "line_search_sufficient_decrease", line_search_sufficient_decrease,
                  "must be in (0, 0.5)");
  if (!(line_search_curvature > line_search_sufficient_decrease && line_search_curvature < 1.0))
    return Reject(error, "line_search_curvature", line_search_curvature,
                  "must be in (line_search_sufficient_decrease, 1)");
  if (!(line_search_max_evaluations >= 1))
    return Reject(error, "line_search_max_evaluations", line_search_max_evaluations,
                  "must be >= 1");
  if (!(line_search_cost_noise >= 0.0 && line_search_cost_noise < 1.0))
    return Reject(error, "line_search_cost_noise", line_search_cost_noise, "must be in [0, 1)");
  if (!(sweep_relaxation > 0.0 && std::isfinite(sweep_relaxation)))
    return Reject(error, "sweep_relaxation", sweep_relaxation, "must be finite and > 0");
  if (!(sweep_max_halvings >= 0))
    return Reject(error, "sweep_max_halvings", sweep_max_halvings, "must be >= 0");
  if (!(sweep_anderson_memory >= 0 && sweep_anderson_memory <= 100))
    return Reject(error, "sweep_anderson_memory", sweep_anderson_memory, "must be in [0, 100]");
  if (!(newton_cg_max_cg_iterations >= 1))
    return Reject(error, "newton_cg_max_cg_iterations", newton_cg_max_cg_iterations,
                  "must be >= 1");
  if (!(newton_cg_max_forcing > 0.0 && newton_cg_max_forcing < 1.0))
    return Reject(error, "newton_cg_max_forcing", newton_cg_max_forcing, "must be in (0, 1)");
  if (!(newton_cg_difference_step > 0.0 && newton_cg_difference_step <= 0.1))
    return Reject(error, "newton_cg_difference_step", newton_cg_difference_step,
                  "must be in (0, 0.1]");
  if (!(continuation_rtol > 0.0 && continuation_rtol < 1.0))
    return Reject(error, "continuation_rtol", continuation_rtol, "must be in (0, 1)");
  if (!(continuation_gradient_tolerance >= 0.0))
    return Reject(error, "continuation_gradient_tolerance", continuation_gradient_tolerance,
                  "must be >= 0");
  if (!(mesh_continuation_intervals >= 0))
    return Reject(error, "mesh_continuation_intervals", mesh_continuation_intervals,
                  "must be >= 0");
  if (!(mesh_continuation_gradient_tolerance >= 0.0))
    return Reject(error, "mesh_continuation_gradient_tolerance",
                  mesh_continuation_gradient_tolerance, "must be >= 0");
  std::string integrator_error;
  if (!integrator.IsValid(&integrator_error)) {
    if (error) *error = "SolverOptions.integrator: " + integrator_error;
    return false;
  }
  return true;
}

}  // namespace ocp
