#include "ocp/solver_options.h"

#include "common/reject_option.h"

namespace ocp {
using common::Reject;

bool ContinuationOptions::IsValid(std::string* error) const {
  return Validate("ContinuationOptions", error);
}

bool ContinuationOptions::Validate(const char* owner, std::string* error) const {
  if (!(continuation_rtol > 0.0 && continuation_rtol < 1.0))
    return Reject(error, owner, "continuation_rtol", continuation_rtol, "must be in (0, 1)");
  if (!(continuation_gradient_tolerance >= 0.0))
    return Reject(error, owner, "continuation_gradient_tolerance", continuation_gradient_tolerance,
                  "must be >= 0");
  if (!(mesh_continuation_intervals >= 0))
    return Reject(error, owner, "mesh_continuation_intervals", mesh_continuation_intervals,
                  "must be >= 0");
  if (!(mesh_continuation_gradient_tolerance >= 0.0))
    return Reject(error, owner, "mesh_continuation_gradient_tolerance",
                  mesh_continuation_gradient_tolerance, "must be >= 0");
  return true;
}

bool SolverOptions::IsValid(std::string* error) const {
  if (!MinimizerOptions::Validate("SolverOptions", error)) return false;
  if (!ContinuationOptions::Validate("SolverOptions", error)) return false;
  std::string integrator_error;
  if (!integrator.IsValid(&integrator_error)) {
    if (error) *error = "SolverOptions.integrator: " + integrator_error;
    return false;
  }
  return collocation.IsValid(error);
}

}  // namespace ocp
