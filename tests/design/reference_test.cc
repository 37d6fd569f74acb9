// The design layer's descriptor analyses against the independent minimal-coordinate four-bar of
// problems/reference/four_bar.h (closed-form loop closure, Newton-Euler per link): positions,
// velocities, accelerations, the four bearing forces and the input torque at every grid point, to
// 1e-10 relative, on DS-1 designs (one a few hundredths from the toggle where coupler and rocker
// straighten) and DS-5 designs.
#include <cmath>

#include <gtest/gtest.h>

#include "design/catalogue.h"
#include "design/design_evaluation.h"
#include "problems/reference/four_bar.h"

namespace design {
namespace {

double RelativeError(const Eigen::VectorXd& got, const Eigen::VectorXd& want) {
  return (got - want).cwiseAbs().maxCoeff() / std::max(1.0, want.cwiseAbs().maxCoeff());
}

// Compares every grid point; returns the largest relative error of each quantity group.
void Compare(const DesignEvaluation& e, const problems::FourBar& ref, double theta_offset,
             double omega, double tolerance) {
  double worst[4] = {0, 0, 0, 0};
  for (const GridState& s : e.analysis().points) {
    const problems::FourBarState r = SolveFourBar(ref, theta_offset + s.alpha, omega, 0.0);
    ASSERT_TRUE(r.assembled) << "alpha " << s.alpha;
    Eigen::VectorXd q(9), v(9), a(9), l(9);
    for (int i = 0; i < 3; ++i) {
      q.segment<3>(3 * i) << r.com[i], r.theta[i];
      v.segment<3>(3 * i) << r.com_velocity[i], r.omega[i];
      a.segment<3>(3 * i) << r.com_acceleration[i], r.alpha[i];
    }
    l << r.f_o2, r.f_a, r.f_b, r.f_o4, r.torque;
    // Angles modulo 2 pi.
    Eigen::VectorXd dq = s.q - q;
    for (int i = 0; i < 3; ++i) dq[3 * i + 2] = std::remainder(dq[3 * i + 2], 2 * M_PI);
    worst[0] = std::max(worst[0], dq.cwiseAbs().maxCoeff() / std::max(1.0, q.cwiseAbs().maxCoeff()));
    worst[1] = std::max(worst[1], RelativeError(s.v, v));
    worst[2] = std::max(worst[2], RelativeError(s.a, a));
    worst[3] = std::max(worst[3], RelativeError(s.lambda, l));
  }
  EXPECT_LE(worst[0], tolerance) << "positions";
  EXPECT_LE(worst[1], tolerance) << "velocities";
  EXPECT_LE(worst[2], tolerance) << "accelerations";
  EXPECT_LE(worst[3], tolerance) << "forces and torque";
}

TEST(ReferenceTest, Ds1AnalysesMatchTheLoopClosure) {
  const DesignProblem p = Ds1Problem();
  Eigen::VectorXd optimum(9), toggle(9);
  optimum << 1.43243, 11.3094, 15.2836, -1.3742, 0.459639, -20.684, 20, 1.65012, 0.000359;
  // |A - O4| reaches 7.254 at alpha = +-20 degrees; coupler + rocker = 7.32.
  toggle << 3, 3.76, 3.56, 0, 0, -16.18, 5, 0.5, 0.7;
  for (const Eigen::VectorXd& b : {p.start, optimum, toggle}) {
    SCOPED_TRACE(::testing::Message() << "b = " << b.transpose());
    const DesignEvaluation e(p.mechanism, p.grid, b, p.analysis);
    Compare(e, problems::Ds1FourBar(b), b[3] + b[4], 1.0, 1e-10);
    // The coupler point too.
    for (const GridState& s : e.analysis().points) {
      const problems::FourBarState r = SolveFourBar(problems::Ds1FourBar(b), b[3] + b[4] + s.alpha, 1.0, 0.0);
      const auto pt = MovePoint<double>(1, e.data().points[0].s, s.q, s.v, s.a);
      EXPECT_LE((pt.p - r.point).norm(), 1e-10 * r.point.norm());
      EXPECT_LE((pt.v - r.point_velocity).norm(), 1e-10 * std::max(1.0, r.point_velocity.norm()));
    }
  }
}

TEST(ReferenceTest, Ds5AnalysesMatchNewtonEuler) {
  const DesignProblem p = Ds5Problem(36);
  for (const Eigen::Vector3d& b : {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0.3, 0, 0),
                                   Eigen::Vector3d(0.203, 0.040, 0.0098),
                                   Eigen::Vector3d(2.0, 0.0034, -0.00002)}) {
    SCOPED_TRACE(::testing::Message() << "b = " << b.transpose());
    const DesignEvaluation e(p.mechanism, p.grid, b, p.analysis);
    Compare(e, problems::Ds5FourBar(b), 0.0, kDs5Omega, 1e-10);
  }
}

}  // namespace
}  // namespace design
