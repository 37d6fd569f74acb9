// Forward integration of the sliding masses SM-1a (docs/catalogue.md §2) against the closed form
// x(t) = x0 cos(w t) + (v0 / w) sin(w t), w^2 = (k1 + k2) / (m1 + m2), and the tie force from
// m2 x'' + k2 x = -tie.f (dae::MakeSlidingMasses' sign). Default formulation (GGL) and index 3:
// all constraints are linear here, so index 3 reaches the same tolerances.
#include <cmath>

#include <gtest/gtest.h>

#include "testing/catalogue_models.h"
#include "dae/forward_integrator.h"
#include "tests/dae/forward_test_util.h"

namespace dae {
namespace {

using testing::Grid;
using testing::Options;

constexpr double kX0 = 1.0, kV0 = 2.0, kTf = 1.0;
constexpr double kPositionTol = 1e-8;  // task: x1 vs the closed form to 1e-8
constexpr int kTie = 4;                // lambda = [guide1.fn, guide1.m, guide2.fn, guide2.m, tie.f]

struct Case {
  const char* name;
  Formulation formulation;
  double m1, k1, m2, k2;
};

class SlidingMassesTest : public ::testing::TestWithParam<Case> {};

TEST_P(SlidingMassesTest, MatchesClosedForm) {
  const Case& c = GetParam();
  const DescriptorModel model = MakeSlidingMasses(c.m1, c.k1, c.m2, c.k2, kX0, kV0);
  FunctionControl u(1);
  ForwardIntegrator integrator(model, Options(c.formulation, 1e-10, 1e-12));
  const ConsistentState s0 =
      integrator.MakeConsistent(0.0, model.InitialPositions(), model.InitialVelocities(), u);
  const std::vector<double> times = Grid(0, kTf, 100);
  Trajectory tr;
  const IntegrationResult r = integrator.Solve(s0, kTf, u, times, nullptr, &tr);
  ASSERT_EQ(r.status, IntegrationStatus::kSuccess) << r.message;

  const double w = std::sqrt((c.k1 + c.k2) / (c.m1 + c.m2));
  const double g = 9.81;
  double max_x_err = 0.0, max_tie_err = 0.0, max_guide_err = 0.0, max_tie = 0.0;
  for (size_t k = 0; k < times.size(); ++k) {
    const double t = times[k];
    const double x = kX0 * std::cos(w * t) + (kV0 / w) * std::sin(w * t);
    const double xdd = -w * w * x;
    const double tie = -(c.m2 * xdd + c.k2 * x);
    max_x_err = std::max({max_x_err, std::abs(tr.q(0, k) - x), std::abs(tr.q(3, k) - x)});
    max_tie_err = std::max(max_tie_err, std::abs(tr.lambda(kTie, k) - tie));
    max_tie = std::max(max_tie, std::abs(tie));
    // The guides carry the weights (fn = m g) and no moment.
    max_guide_err = std::max({max_guide_err, std::abs(tr.lambda(0, k) - c.m1 * g),
                              std::abs(tr.lambda(2, k) - c.m2 * g), std::abs(tr.lambda(1, k)),
                              std::abs(tr.lambda(3, k))});
  }
  EXPECT_LT(max_x_err, kPositionTol);
  // Relative to the spring force scale k2 |x| (the tie force is identically 0 when k1/m1 = k2/m2).
  const double force_scale = c.k2 * (kX0 + kV0 / w);
  EXPECT_LT(max_tie_err, 1e-6 * force_scale) << "max |tie| = " << max_tie;
  EXPECT_LT(max_guide_err, 1e-6 * c.m1 * g);
  EXPECT_LT(tr.phi_norm.maxCoeff(), 1e-10);
  EXPECT_LT(tr.phi_dot_norm.maxCoeff(), 1e-8);

  // Energy: kinetic + spring potential + gravity (constant here) is conserved.
  const double e0 = model.KineticEnergy(tr.v.col(0)) + model.PotentialEnergy(tr.q.col(0));
  for (size_t k = 0; k < times.size(); ++k) {
    const double e = model.KineticEnergy(tr.v.col(k)) + model.PotentialEnergy(tr.q.col(k));
    EXPECT_NEAR(e, e0, 1e-7 * std::abs(e0)) << "t = " << times[k];
  }
}

INSTANTIATE_TEST_SUITE_P(
    Formulations, SlidingMassesTest,
    ::testing::Values(
        // SM-1a: k1/m1 = k2/m2, the tie force vanishes.
        Case{"sm1a_ggl", Formulation::kGGL, 10.0, 20.0, 5.0, 10.0},
        Case{"sm1a_index3", Formulation::kIndex3, 10.0, 20.0, 5.0, 10.0},
        // k2 = 20: the tie transmits (m2 w^2 - k2) x = -6.67 x.
        Case{"loaded_tie_ggl", Formulation::kGGL, 10.0, 20.0, 5.0, 20.0},
        Case{"loaded_tie_index3", Formulation::kIndex3, 10.0, 20.0, 5.0, 20.0}),
    [](const ::testing::TestParamInfo<Case>& i) { return std::string(i.param.name); });

}  // namespace
}  // namespace dae
