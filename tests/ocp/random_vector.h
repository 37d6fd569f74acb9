// A reproducible vector of uniform entries in [-1, 1] for the tests in this folder.
#pragma once

#include <random>

#include <Eigen/Core>

namespace ocp_test {

inline Eigen::VectorXd RandomVector(int n, unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> d(-1.0, 1.0);
  Eigen::VectorXd x(n);
  for (int i = 0; i < n; ++i) x[i] = d(gen);
  return x;
}

}  // namespace ocp_test
