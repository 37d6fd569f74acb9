// Reference values of the constrained control problems of docs/catalogue.md §7 (PD-2c, PD-2d,
// MP-3c, MP-3d) for acceptance tests of the descriptor solver, from the minimal-coordinate Radau
// IIA collocation reference (collocation_reference.h; CollocationCase::Catalogue(id) states
// each problem). How they were produced, and reproduced:
//   build/tests/problems/problems_collocation_reference_test --gtest_also_run_disabled_tests
//       --gtest_filter='*PrintReferenceTable*'
// solves each problem on uniform meshes of 80, 160, 320 (MP-3c also 640) intervals, each
// warm-started from the previous, IPOPT tol 1e-11, and prints the finest solution's values;
// J_change is |J(finest) - J(next coarser)|, the mesh study's error estimate (docs/catalogue.md
// §7 has the whole study). tests/problems/collocation_reference_test.cc checks these values
// against fresh solves on coarser meshes.
//
// Conventions: u at t_samples (PD: u; MP: u1, u2); terminal_multiplier is IPOPT's nu of the
// terminal equalities x(tf) = target in the minimal state order (PD: theta, omega; MP: th1, th2,
// w1, w2) with Lagrangian J + nu^T g, so dJ*/d target = -nu (0 where the problem has none);
// path_multiplier_integral is the integral over [0, tf] of the multiplier density mu(t) >= 0 of
// |shoulder force| <= force_bound, so dJ*/d force_bound = -path_multiplier_integral.
#pragma once

#include <string>

namespace problems {

struct ConstrainedReference {
  const char* id;
  double J;
  double J_change;  // mesh study: |J(N) - J(N/2)| at the finest N
  int intervals;    // finest N
  double tf;
  double k;         // spring stiffness (MP-3d; 0 elsewhere)
  int nu;
  double t_samples[5];
  double u_samples[5][2];
  double terminal_multiplier[4];
  double path_multiplier_integral;
  double arc_end;     // MP-3c: end of the arc on |shoulder force| = 24 N (it starts at t = 0)
  double max_abs_u;   // max |u_j| over the collocation points
};

// The reference of id ("PD-2c", "PD-2d", "MP-3c", "MP-3d"), nullptr for any other id.
const ConstrainedReference* FindConstrainedReference(const std::string& id);

}  // namespace problems
