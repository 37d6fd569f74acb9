#pragma once

#include <string>

namespace dae {

// Which first-order form of the equations of motion IDAS integrates (DESIGN.md 1):
//  kIndex3: y = [q, v, lambda], F = [q' - v, M v' - Phi_q^T lambda - f, Phi]
//  kGGL:    y = [q, v, lambda, mu], F = [q' - v + Phi_q^T mu, M v' - Phi_q^T lambda - f, Phi,
//           Phi_q v] (Gear-Gupta-Leimkuhler stabilized index 2; mu = 0 on the exact solution)
enum class Formulation { kIndex3, kGGL };

const char* FormulationName(Formulation f);
bool ParseFormulation(const std::string& name, Formulation* f);  // "index3" | "ggl"

struct IntegratorOptions {
  // The default is the formulation that measures best (README, "Forward integration").
  Formulation formulation = Formulation::kGGL;
  double rtol = 1e-9;
  double atol = 1e-11;       // on q; velocities and multipliers get their own scaling
  long max_steps = 500000;   // per segment
  double initial_step = 0.0; // 0: chosen by the integrator
  int max_order = 5;

  // Absolute tolerances of the other components, as multiples of atol. Components left out of
  // the local error test (multipliers always, velocities for index 3) still enter IDAS's Newton
  // convergence test with these weights (DESIGN.md 1, table).
  double velocity_atol_factor = 1.0;
  double multiplier_atol_factor = 1e6;
  // Whether the velocities enter the local error test. kAuto: yes for kGGL, no for kIndex3.
  enum class VelocityErrorTest { kAuto, kInclude, kExclude };
  VelocityErrorTest velocity_error_test = VelocityErrorTest::kAuto;
  // IDAAdjInit: steps between adjoint checkpoints (record_for_adjoint).
  int checkpoint_steps = 100;

  bool IsValid(std::string* error) const;
};

}  // namespace dae
