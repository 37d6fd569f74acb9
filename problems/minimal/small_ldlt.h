// A small dense LDL^T solve, templated on the scalar so the same code runs on doubles and on
// the dual numbers of the reference solver. The generalized mass matrices it is used for are
// symmetric positive definite, so no pivoting (and no square root) is needed.
#pragma once

#include <vector>

namespace problems {

// Solves A x = b in place: a is n x n row-major (overwritten by the factors), b becomes x.
template <class T>
void SolveSpd(int n, std::vector<T>* a_ptr, std::vector<T>* b_ptr) {
  std::vector<T>& a = *a_ptr;
  std::vector<T>& b = *b_ptr;
  // Factor: a holds L (unit lower, strictly below the diagonal) and D (on the diagonal).
  for (int j = 0; j < n; ++j) {
    for (int k = 0; k < j; ++k) a[j * n + j] = a[j * n + j] - a[j * n + k] * a[j * n + k] * a[k * n + k];
    for (int i = j + 1; i < n; ++i) {
      for (int k = 0; k < j; ++k)
        a[i * n + j] = a[i * n + j] - a[i * n + k] * a[j * n + k] * a[k * n + k];
      a[i * n + j] = a[i * n + j] / a[j * n + j];
    }
  }
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < i; ++k) b[i] = b[i] - a[i * n + k] * b[k];
  for (int i = 0; i < n; ++i) b[i] = b[i] / a[i * n + i];
  for (int i = n - 1; i >= 0; --i)
    for (int k = i + 1; k < n; ++k) b[i] = b[i] - a[k * n + i] * b[k];
}

}  // namespace problems
