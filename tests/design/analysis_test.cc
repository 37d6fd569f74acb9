// Driven-mechanism analyses (design/analysis.h): the DS-1 start design's numbers quoted in the
// spec, the state equations' residuals at every grid point, the input torque's power balance,
// and an unassemblable design reported with its input value and joint.
#include <cmath>

#include <gtest/gtest.h>

#include "common/input_error.h"
#include "design/analysis.h"
#include "design/catalogue.h"
#include "design/design_evaluation.h"

namespace design {
namespace {

TEST(AnalysisTest, Ds1StartDesignMatchesTheSpec) {
  const DesignProblem p = Ds1Problem();
  const DesignEvaluation e(p.mechanism, p.grid, p.start, p.analysis);
  const GridState& mid = e.analysis().points[9];  // alpha = 0
  ASSERT_NEAR(mid.alpha, 0.0, 1e-15);
  auto point = [&](int body, const Eigen::Vector2d& s) {
    return MovePoint<double>(body, s, mid.q, mid.v, mid.a).p;
  };
  const auto& m = e.data();
  const Eigen::Vector2d a = point(0, m.joints[1].s_i), b = point(1, m.joints[2].s_i),
                        pp = point(1, m.points[0].s);
  EXPECT_NEAR(a.x(), 3.0, 1e-12);
  EXPECT_NEAR(a.y(), -16.18, 1e-12);
  // B closed form (isosceles: coupler = rocker = 12 over the 7-long gap A-O4); the spec quotes
  // these rounded (B.y -4.703, P.y 0.193, deviation 0.649), hence 2e-3 on its numbers.
  EXPECT_NEAR(b.x(), 6.5, 1e-12);
  EXPECT_NEAR(b.y(), -16.18 + std::sqrt(144.0 - 12.25), 1e-12);
  EXPECT_NEAR(b.y(), -4.703, 2e-3);
  EXPECT_NEAR(pp.x(), 5.487, 2e-3);
  EXPECT_NEAR(pp.y(), 0.193, 2e-3);
  // Largest |y_P| over the grid and the travel.
  const Eigen::VectorXd above = e.PointValues(p.constraints[0].functional);
  EXPECT_NEAR(above.maxCoeff() + p.start[8], 0.649, 2e-3);
  const double travel = 4.0 - e.Value(p.constraints[2].functional);
  EXPECT_NEAR(travel, 4.62, 5e-3);
}

TEST(AnalysisTest, StateEquationsHoldAtEveryGridPoint) {
  const DesignProblem p = Ds5Problem(24);
  const DesignEvaluation e(p.mechanism, p.grid, Eigen::Vector3d(0.3, 0.02, -0.01), p.analysis);
  for (const GridState& s : e.analysis().points) {
    Eigen::VectorXd r;
    StateResiduals<double, double>(e.data(), s.q, s.v, s.a, s.lambda, s.alpha, p.grid.rates, &r);
    EXPECT_LT(r.cwiseAbs().maxCoeff(), 1e-11) << "alpha " << s.alpha;
  }
}

// Power balance: the input torque times the crank speed is the rate of the kinetic energy.
TEST(AnalysisTest, InputTorquePowerIsKineticEnergyRate) {
  const DesignProblem p = Ds5Problem(24);
  const DesignEvaluation e(p.mechanism, p.grid, Eigen::Vector3d(0.3, 0.02, -0.01), p.analysis);
  for (const GridState& s : e.analysis().points) {
    double energy_rate = 0.0;
    for (size_t k = 0; k < e.data().bodies.size(); ++k) {
      const auto& body = e.data().bodies[k];
      const int o = 3 * static_cast<int>(k);
      energy_rate += body.mass * (s.v[o] * s.a[o] + s.v[o + 1] * s.a[o + 1]) +
                     body.inertia * s.v[o + 2] * s.a[o + 2];
    }
    const double torque = s.lambda[8];
    EXPECT_NEAR(torque * kDs5Omega, energy_rate, 1e-10 * std::max(1.0, std::abs(energy_rate)));
  }
}

TEST(AnalysisTest, UnassemblableDesignNamesInputAndJoint) {
  const DesignProblem p = Ds1Problem();
  Eigen::VectorXd b = p.start;
  b[1] = 2.0;  // coupler 2 and rocker 12 cannot reach across the 16-long gap
  try {
    const DesignEvaluation e(p.mechanism, p.grid, b, p.analysis);
    FAIL() << "assembled";
  } catch (const AssemblyError& error) {
    EXPECT_NEAR(error.alpha(), p.grid.alphas[0], 1e-15);
    EXPECT_NE(std::string(error.what()).find("cannot assemble at alpha = -0.349066"),
              std::string::npos) << error.what();
    EXPECT_NE(error.constraint().find("joint '"), std::string::npos) << error.constraint();
  }
}

TEST(AnalysisTest, DriversThatLeaveOrRemoveFreedomAreInputErrors) {
  MechanismData<double> m = Ds1Mechanism().Build(Ds1Problem().start);
  MechanismData<double> free = m;
  free.drivers.clear();
  free.drivers.push_back({"hold", 1, 0, 0.0, 0.0});
  free.joints.pop_back();
  EXPECT_THROW(CheckMechanism(free), common::InputError);
  MechanismData<double> over = m;
  over.drivers.push_back({"extra", 2, kGround, 0.0, 1.0});
  try {
    CheckMechanism(over);
    FAIL();
  } catch (const common::InputError& error) {
    EXPECT_NE(std::string(error.what()).find("over-constrained by 1"), std::string::npos);
  }
}

}  // namespace
}  // namespace design
