#include "problems/minimal/minimal_pendulum.h"

#include "common/input_error.h"

namespace problems {

MinimalPendulum::MinimalPendulum(double m, double l, double g) : m_(m), l_(l), g_(g) {
  if (!(m > 0.0)) throw common::InputError("MinimalPendulum", "mass must be positive");
  if (!(l > 0.0)) throw common::InputError("MinimalPendulum", "half-length must be positive");
}

double MinimalPendulum::EnergyImpl(const double* x) const {
  // Rotation about the pin: inertia I + m l^2 = 4/3 m l^2.
  return 0.5 * (4.0 / 3.0) * m_ * l_ * l_ * x[1] * x[1] + m_ * g_ * l_ * std::sin(x[0]);
}

}  // namespace problems
