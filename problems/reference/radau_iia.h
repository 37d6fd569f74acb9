// The 3-stage Radau IIA collocation scheme (order 5, stiffly accurate: its last stage is the
// interval's end point) on the unit interval, and the Lagrange bases the collocation
// reference uses to interpolate its solution:
//   state   degree 3 through tau = 0, c1, c2, c3 = 1 (the collocation polynomial itself);
//   control degree 2 through c1, c2, c3 (the control is a variable at the collocation points).
#pragma once

#include <array>
#include <cmath>

namespace problems {
namespace radau {

constexpr int kStages = 3;

// Nodes c_j, matrix A_jk and weights b_k (= the last row of A).
struct Tableau {
  std::array<double, kStages> c;
  std::array<std::array<double, kStages>, kStages> A;
  std::array<double, kStages> b;
};

inline const Tableau& Coefficients() {
  static const Tableau t = [] {
    const double s6 = std::sqrt(6.0);
    Tableau r;
    r.c = {(4.0 - s6) / 10.0, (4.0 + s6) / 10.0, 1.0};
    r.A = {{{(88.0 - 7.0 * s6) / 360.0, (296.0 - 169.0 * s6) / 1800.0, (-2.0 + 3.0 * s6) / 225.0},
            {(296.0 + 169.0 * s6) / 1800.0, (88.0 + 7.0 * s6) / 360.0, (-2.0 - 3.0 * s6) / 225.0},
            {(16.0 - s6) / 36.0, (16.0 + s6) / 36.0, 1.0 / 9.0}}};
    r.b = r.A[2];
    return r;
  }();
  return t;
}

// Lagrange basis on the nodes {0, c1, c2, c3} at s in [0, 1] (state interpolation).
inline std::array<double, kStages + 1> StateBasis(double s) {
  const Tableau& t = Coefficients();
  const std::array<double, kStages + 1> nodes = {0.0, t.c[0], t.c[1], t.c[2]};
  std::array<double, kStages + 1> l{};
  for (int a = 0; a <= kStages; ++a) {
    l[a] = 1.0;
    for (int b = 0; b <= kStages; ++b)
      if (b != a) l[a] *= (s - nodes[b]) / (nodes[a] - nodes[b]);
  }
  return l;
}

// Lagrange basis on the nodes {c1, c2, c3} at s in [0, 1] (control interpolation).
inline std::array<double, kStages> ControlBasis(double s) {
  const Tableau& t = Coefficients();
  std::array<double, kStages> l{};
  for (int a = 0; a < kStages; ++a) {
    l[a] = 1.0;
    for (int b = 0; b < kStages; ++b)
      if (b != a) l[a] *= (s - t.c[b]) / (t.c[a] - t.c[b]);
  }
  return l;
}

}  // namespace radau
}  // namespace problems
