#include "dae/integrator_options.h"

#include <cmath>

namespace dae {

const char* FormulationName(Formulation f) {
  switch (f) {
    case Formulation::kIndex3:
      return "index3";
    case Formulation::kGGL:
      return "ggl";
  }
  return "unknown";
}

bool ParseFormulation(const std::string& name, Formulation* f) {
  if (name == "index3") {
    *f = Formulation::kIndex3;
    return true;
  }
  if (name == "ggl") {
    *f = Formulation::kGGL;
    return true;
  }
  return false;
}

bool IntegratorOptions::IsValid(std::string* error) const {
  auto fail = [error](const std::string& what) {
    if (error) *error = what;
    return false;
  };
  if (formulation != Formulation::kIndex3 && formulation != Formulation::kGGL)
    return fail("formulation must be index3 or ggl");
  if (!(rtol > 0.0 && rtol < 1.0))
    return fail("rtol must lie in (0, 1), got " + std::to_string(rtol));
  if (!(atol > 0.0 && std::isfinite(atol)))
    return fail("atol must be positive, got " + std::to_string(atol));
  if (max_steps < 1) return fail("max_steps must be at least 1, got " + std::to_string(max_steps));
  if (!(initial_step >= 0.0 && std::isfinite(initial_step)))
    return fail("initial_step must be >= 0 (0: automatic), got " + std::to_string(initial_step));
  if (max_order < 1 || max_order > 5)
    return fail("max_order must lie in 1..5, got " + std::to_string(max_order));
  if (!(velocity_atol_factor > 0.0 && std::isfinite(velocity_atol_factor)))
    return fail("velocity_atol_factor must be positive");
  if (!(multiplier_atol_factor > 0.0 && std::isfinite(multiplier_atol_factor)))
    return fail("multiplier_atol_factor must be positive");
  if (checkpoint_steps < 1) return fail("checkpoint_steps must be at least 1");
  return true;
}

}  // namespace dae
