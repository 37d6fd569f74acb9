#include "problems/minimal/minimal_two_link_arm.h"

#include "common/input_error.h"

namespace problems {

MinimalTwoLinkArm::MinimalTwoLinkArm(double m1, double l1, double m2, double l2, double g)
    : m1_(m1), l1_(l1), m2_(m2), l2_(l2), g_(g) {
  if (!(m1 > 0.0) || !(m2 > 0.0))
    throw common::InputError("MinimalTwoLinkArm", "link masses must be positive");
  if (!(l1 > 0.0) || !(l2 > 0.0))
    throw common::InputError("MinimalTwoLinkArm", "link half-lengths must be positive");
  a_ = m1 * l1 * l1 + 4.0 * m2 * l1 * l1 + m1 * l1 * l1 / 3.0;
  b_ = 2.0 * m2 * l1 * l2;
  c_ = m2 * l2 * l2 + m2 * l2 * l2 / 3.0;
}

double MinimalTwoLinkArm::EnergyImpl(const double* x) const {
  const double kinetic = 0.5 * (a_ * x[2] * x[2] + 2.0 * b_ * std::cos(x[0] - x[1]) * x[2] * x[3] +
                                c_ * x[3] * x[3]);
  const double potential =
      g_ * (m1_ * l1_ * std::sin(x[0]) + m2_ * (2.0 * l1_ * std::sin(x[0]) + l2_ * std::sin(x[1])));
  return kinetic + potential;
}

}  // namespace problems
