// The end-state part of the chains' cost at the target (docs/benchmarks.md §6, why the long chains
// do not converge): the terminal penalties alpha/2 |delta|^2 + beta/2 |omega|^2 plus the term
// w g sum_k M_k^2 v_c,y(tf) that the reaction-force cost 1/2 w int |lambda_k|^2 holds (test
// ChainTest.ReactionImpulsesAreTheMomentumChangesOfTheLinksBelow), with the centres of mass'
// velocities taken from the descriptor model's own consistent state. Its Hessian couples delta_1
// and omega_1 by c_1 = w g l (S_1 + 2 sum_{b>1} S_b), S_b = M_1 + .. + M_b: below alpha = beta =
// 100 on CH-16 (positive definite), far above on CH-32, where no minimum near the target is left.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "testing/catalogue_models.h"
#include "dae/consistent_state.h"

namespace dae {
namespace {

constexpr double kG = 9.81, kHalfLength = 0.25, kWeight = 0.01, kAlpha = 100, kBeta = 100;

// The end-state cost with delta_1 = d, omega_1 = o, every other link hanging at rest.
double EndStateCost(const DescriptorModel& model, int n, double d, double o) {
  Eigen::VectorXd q = model.InitialPositions(), v = Eigen::VectorXd::Zero(model.nq());
  std::vector<int> held_q, held_v;
  for (int b = 0; b < n; ++b) {
    q[3 * b + 2] = -M_PI / 2 + (b == 0 ? d : 0.0);
    v[3 * b + 2] = b == 0 ? o : 0.0;
    held_q.push_back(3 * b + 2);
    held_v.push_back(3 * b + 2);
  }
  ConsistencyOptions options;
  options.max_correction = 100;  // the positions follow the angles from the files' initial tilt
  const ConsistentState x = ProjectToConsistentState(model, 0.0, q, v, Eigen::VectorXd::Zero(n),
                                                     held_q, held_v, options);
  double cost = 0.5 * kAlpha * d * d + 0.5 * kBeta * o * o;
  for (int k = 0; k < n; ++k) {
    double momentum_y = 0.0;  // of links k..N (m = 1): M_k v_c,y
    for (int b = k; b < n; ++b) momentum_y += x.v[3 * b + 1];
    cost += kWeight * kG * (n - k) * momentum_y;  // w g M_k^2 v_c,y
  }
  return cost;
}

double ClosedFormCoupling(int n) {
  std::vector<double> s(n);
  double sum = 0.0;
  for (int b = 0; b < n; ++b) s[b] = (sum += n - b);
  double tail = 0.0;
  for (int b = 1; b < n; ++b) tail += s[b];
  return kWeight * kG * kHalfLength * (s[0] + 2 * tail);
}

TEST(ChainEndState, CouplingOfTheTopLinkMakesTheCostIndefiniteFromThirtyTwoLinks) {
  const double h = 1e-3;
  for (const int n : {16, 32}) {
    const DescriptorModel model = MakeChain(n);
    const auto e = [&](double d, double o) { return EndStateCost(model, n, d, o); };
    const double e0 = e(0, 0);
    const double coupling = (e(h, h) - e(h, -h) - e(-h, h) + e(-h, -h)) / (4 * h * h);
    const double curvature_delta = (e(h, 0) - 2 * e0 + e(-h, 0)) / (h * h);
    const double curvature_omega = (e(0, h) - 2 * e0 + e(0, -h)) / (h * h);
    // Differences of the model's state against the closed form: measured 1.7e-7 relative.
    EXPECT_NEAR(coupling, ClosedFormCoupling(n), 1e-5 * ClosedFormCoupling(n)) << n;
    EXPECT_NEAR(curvature_delta, kAlpha, 1e-3) << n;  // the term is flat in delta at rest
    EXPECT_NEAR(curvature_omega, kBeta, 1e-3) << n;
    // Least eigenvalue of the 2 x 2 block [alpha c; c beta] (docs/benchmarks.md §6: 27 and -460).
    const double least = 0.5 * (curvature_delta + curvature_omega) -
                         std::hypot(0.5 * (curvature_delta - curvature_omega), coupling);
    if (n == 16) EXPECT_NEAR(least, 27.0, 0.1);
    if (n == 32) EXPECT_NEAR(least, -460.3, 0.1);
  }
}

}  // namespace
}  // namespace dae
