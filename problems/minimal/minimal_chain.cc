#include "problems/minimal/minimal_chain.h"

#include "common/input_error.h"

namespace problems {

MinimalChain::MinimalChain(int n, double m, double l, double g)
    : n_(n), m_(m), l_(l), g_(g), inertia_(m * l * l / 3.0) {
  if (n < 1) throw common::InputError("MinimalChain", "needs at least one link");
  if (!(m > 0.0)) throw common::InputError("MinimalChain", "link mass must be positive");
  if (!(l > 0.0)) throw common::InputError("MinimalChain", "link half-length must be positive");
  auto a = [&](int i, int k) { return k < i ? 2.0 * l : (k == i ? l : 0.0); };
  mu_.assign(n * n, 0.0);
  c_.assign(n, 0.0);
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) c_[j] += g * m * a(i, j);
    for (int k = 0; k < n; ++k)
      for (int i = 0; i < n; ++i) mu_[j * n + k] += m * a(i, j) * a(i, k);
  }
}

double MinimalChain::EnergyImpl(const double* x) const {
  const double* w = x + n_;
  double energy = 0.0;
  for (int j = 0; j < n_; ++j) {
    energy += c_[j] * std::sin(x[j]) + 0.5 * inertia_ * w[j] * w[j];
    for (int k = 0; k < n_; ++k)
      energy += 0.5 * mu_[j * n_ + k] * std::cos(x[j] - x[k]) * w[j] * w[k];
  }
  return energy;
}

}  // namespace problems
