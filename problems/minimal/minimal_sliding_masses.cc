#include "problems/minimal/minimal_sliding_masses.h"

#include "common/input_error.h"

namespace problems {

MinimalSlidingMasses::MinimalSlidingMasses(double m1, double k1, double m2, double k2, double g)
    : m1_(m1), k1_(k1), m2_(m2), k2_(k2), g_(g) {
  if (!(m1 > 0.0) || !(m2 > 0.0))
    throw common::InputError("MinimalSlidingMasses", "masses must be positive");
  if (!(k1 + k2 >= 0.0))
    throw common::InputError("MinimalSlidingMasses", "total spring stiffness must be non-negative");
}

double MinimalSlidingMasses::EnergyImpl(const double* x) const {
  // The masses stay at y = 0: gravity does no work.
  return 0.5 * (m1_ + m2_) * x[1] * x[1] + 0.5 * (k1_ + k2_) * x[0] * x[0];
}

}  // namespace problems
