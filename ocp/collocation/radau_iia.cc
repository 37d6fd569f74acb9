#include "ocp/collocation/radau_iia.h"

#include <cmath>

namespace ocp {
namespace collocation {

RadauIIA::RadauIIA() {
  const double r6 = std::sqrt(6.0);
  c << (4.0 - r6) / 10.0, (4.0 + r6) / 10.0, 1.0;
  b << (16.0 - r6) / 36.0, (16.0 + r6) / 36.0, 1.0 / 9.0;
  tau << 0.0, c[0], c[1], c[2];
  // l_k'(tau_j) = sum_{m != k} 1/(tau_k - tau_m) prod_{l != k, m} (tau_j - tau_l)/(tau_k - tau_l).
  for (int j = 0; j < 3; ++j) {
    for (int k = 0; k < 4; ++k) {
      double sum = 0.0;
      for (int m = 0; m < 4; ++m) {
        if (m == k) continue;
        double prod = 1.0 / (tau[k] - tau[m]);
        for (int l = 0; l < 4; ++l)
          if (l != k && l != m) prod *= (tau[j + 1] - tau[l]) / (tau[k] - tau[l]);
        sum += prod;
      }
      D(j, k) = sum;
    }
  }
}

Eigen::Vector4d RadauIIA::Basis(double s) const {
  Eigen::Vector4d l;
  for (int k = 0; k < 4; ++k) {
    double prod = 1.0;
    for (int m = 0; m < 4; ++m)
      if (m != k) prod *= (s - tau[m]) / (tau[k] - tau[m]);
    l[k] = prod;
  }
  return l;
}

Eigen::Vector4d RadauIIA::BasisDerivative(double s) const {
  Eigen::Vector4d d;
  for (int k = 0; k < 4; ++k) {
    double sum = 0.0;
    for (int m = 0; m < 4; ++m) {
      if (m == k) continue;
      double prod = 1.0 / (tau[k] - tau[m]);
      for (int l = 0; l < 4; ++l)
        if (l != k && l != m) prod *= (s - tau[l]) / (tau[k] - tau[l]);
      sum += prod;
    }
    d[k] = sum;
  }
  return d;
}

const RadauIIA& Radau() {
  static const RadauIIA rule;
  return rule;
}

}  // namespace collocation
}  // namespace ocp
