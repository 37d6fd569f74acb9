// Invalid input throws common::InputError naming the culprit (joint, body, option); numerical
// trouble inside a solve is a kFailure result with a message naming time and segment
// (docs/architecture.md §4).
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "testing/catalogue_models.h"
#include "dae/forward_integrator.h"
#include "common/input_error.h"
#include "tests/dae/forward_test_util.h"

namespace dae {
namespace {

using ::testing::HasSubstr;
using testing::Options;

constexpr double kTheta0 = -0.5236;

DescriptorModel Pendulum() { return MakePendulum(10.0, 1.0, kTheta0, 1.0); }

// Runs f, expects an common::InputError and returns its message.
template <typename F>
std::string InputErrorOf(F&& f) {
  try {
    f();
  } catch (const common::InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no common::InputError thrown";
  return "";
}

TEST(ForwardErrors, InitialStateFarFromTheManifoldNamesTheBody) {
  const DescriptorModel model = Pendulum();
  ForwardIntegrator integrator(model, IntegratorOptions());
  FunctionControl u(1);
  Eigen::VectorXd q0 = model.InitialPositions();
  q0[0] += 0.5;  // the rod's centre half a length off its pin circle
  const std::string msg = InputErrorOf(
      [&] { integrator.MakeConsistent(0.0, q0, model.InitialVelocities(), u); });
  EXPECT_THAT(msg, HasSubstr("initial state"));
  EXPECT_THAT(msg, HasSubstr("body 'rod'"));
  EXPECT_THAT(msg, HasSubstr("inconsistent"));
  // Allowed to move that far, the projection succeeds and lands on the manifold.
  const ConsistentState s =
      integrator.MakeConsistent(0.0, q0, model.InitialVelocities(), u, {}, {}, 1.0);
  ModelData data = model.CreateData();
  model.Calc(s.q, s.v, Eigen::VectorXd::Zero(1), &data);
  EXPECT_LT(data.phi.lpNorm<Eigen::Infinity>(), 1e-13);
}

TEST(ForwardErrors, InconsistentVelocityNamesTheBody) {
  const DescriptorModel model = Pendulum();
  ForwardIntegrator integrator(model, IntegratorOptions());
  FunctionControl u(1);
  Eigen::VectorXd v0 = model.InitialVelocities();
  v0[1] += 2.0;
  const std::string msg = InputErrorOf(
      [&] { integrator.MakeConsistent(0.0, model.InitialPositions(), v0, u); });
  EXPECT_THAT(msg, HasSubstr("body 'rod'"));
  EXPECT_THAT(msg, HasSubstr("velocity"));
}

TEST(ForwardErrors, UnreachableHeldCoordinateNamesTheJoint) {
  // x held at 3 l: the pin cannot be satisfied by moving y and theta.
  const DescriptorModel model = Pendulum();
  ForwardIntegrator integrator(model, IntegratorOptions());
  FunctionControl u(1);
  Eigen::VectorXd q0 = model.InitialPositions();
  q0[0] = 3.0;
  const std::string msg = InputErrorOf([&] {
    integrator.MakeConsistent(0.0, q0, model.InitialVelocities(), u, {0}, {}, 10.0);
  });
  EXPECT_THAT(msg, HasSubstr("joint 'pin'"));
}

TEST(ForwardErrors, EverythingHeldOffTheManifoldNamesTheJoint) {
  const DescriptorModel model = Pendulum();
  ForwardIntegrator integrator(model, IntegratorOptions());
  FunctionControl u(1);
  Eigen::VectorXd q0 = model.InitialPositions();
  q0[1] += 0.1;
  const std::string msg = InputErrorOf([&] {
    integrator.MakeConsistent(0.0, q0, model.InitialVelocities(), u, {0, 1, 2}, {}, 10.0);
  });
  EXPECT_THAT(msg, HasSubstr("joint 'pin'"));
}

TEST(ForwardErrors, HeldCoordinatesAreKeptExactly) {
  // Pendulum given by theta alone: x and y come from the constraint (docs/catalogue.md §3).
  const DescriptorModel model = Pendulum();
  ForwardIntegrator integrator(model, IntegratorOptions());
  FunctionControl u(1);
  const Eigen::VectorXd q0 = Eigen::Vector3d(0.0, 0.0, kTheta0);
  const Eigen::VectorXd v0 = Eigen::Vector3d(0.0, 0.0, 1.0);
  const ConsistentState s = integrator.MakeConsistent(0.0, q0, v0, u, {2}, {2}, 10.0);
  EXPECT_EQ(s.q[2], kTheta0);
  EXPECT_EQ(s.v[2], 1.0);
  EXPECT_NEAR(s.q[0], std::cos(kTheta0), 1e-14);
  EXPECT_NEAR(s.q[1], std::sin(kTheta0), 1e-14);
  EXPECT_NEAR(s.v[0], -std::sin(kTheta0), 1e-14);
  EXPECT_NEAR(s.v[1], std::cos(kTheta0), 1e-14);
  // Augmented system: theta'' of the minimal model, lambda = m R'' + (0, m g).
  const double a = -(3.0 * 9.81 / 4.0) * std::cos(kTheta0);
  EXPECT_NEAR(s.a[2], a, 1e-12);
  const double c = std::cos(kTheta0), sn = std::sin(kTheta0);
  EXPECT_NEAR(s.lambda[0], 10.0 * (-sn * a - c), 1e-11);
  EXPECT_NEAR(s.lambda[1], 10.0 * (c * a - sn) + 10.0 * 9.81, 1e-11);
}

TEST(ForwardErrors, TooFewStepsIsAFailureWithAMessage) {
  const DescriptorModel model = Pendulum();
  IntegratorOptions o;
  o.max_steps = 5;
  ForwardIntegrator integrator(model, o);
  FunctionControl u(1);
  const ConsistentState s0 =
      integrator.MakeConsistent(0.0, model.InitialPositions(), model.InitialVelocities(), u);
  Trajectory tr;
  const IntegrationResult r = integrator.Solve(s0, 1.0, u, {0.0, 0.5, 1.0}, nullptr, &tr);
  EXPECT_EQ(r.status, IntegrationStatus::kFailure);
  EXPECT_THAT(r.message, HasSubstr("t = "));
  EXPECT_THAT(r.message, HasSubstr("segment 1 of 1"));
  EXPECT_THAT(r.message, HasSubstr("IDA_TOO_MUCH_WORK"));
  EXPECT_THAT(r.message, HasSubstr("max_steps = 5"));
  // The output before the failure is there, the rest is NaN.
  EXPECT_EQ(tr.q(2, 0), s0.q[2]);
  EXPECT_TRUE(std::isnan(tr.q(2, 2)));
}

// A control that throws (or returns NaN) inside the integration: reported, not thrown.
class BrokenControl : public ControlFunction {
 public:
  enum Mode { kThrow, kNaN };
  explicit BrokenControl(Mode mode) : mode_(mode) {}
  int nu() const override { return 1; }
  std::vector<double> Breakpoints() const override { return {0.3, 0.6}; }
  void Eval(double t, int, Eigen::VectorXd* u, Eigen::VectorXd* u_dot) const override {
    *u = Eigen::VectorXd::Zero(1);
    if (u_dot) *u_dot = Eigen::VectorXd::Zero(1);
    if (t > 0.5) {
      if (mode_ == kThrow) throw std::runtime_error("table lookup out of range");
      (*u)[0] = std::numeric_limits<double>::quiet_NaN();
    }
  }

 private:
  Mode mode_;
};

TEST(ForwardErrors, ThrowingControlIsAFailureNamingTheSegment) {
  const DescriptorModel model = Pendulum();
  ForwardIntegrator integrator(model, IntegratorOptions());
  const BrokenControl u(BrokenControl::kThrow);
  const ConsistentState s0 =
      integrator.MakeConsistent(0.0, model.InitialPositions(), model.InitialVelocities(), u);
  Trajectory tr;
  const IntegrationResult r = integrator.Solve(s0, 1.0, u, {0.0, 1.0}, nullptr, &tr);
  EXPECT_EQ(r.status, IntegrationStatus::kFailure);
  EXPECT_THAT(r.message, HasSubstr("segment 2 of 3"));
  EXPECT_THAT(r.message, HasSubstr("table lookup out of range"));
}

TEST(ForwardErrors, NonFiniteControlIsAFailure) {
  const DescriptorModel model = Pendulum();
  ForwardIntegrator integrator(model, IntegratorOptions());
  const BrokenControl u(BrokenControl::kNaN);
  const ConsistentState s0 =
      integrator.MakeConsistent(0.0, model.InitialPositions(), model.InitialVelocities(), u);
  Trajectory tr;
  const IntegrationResult r = integrator.Solve(s0, 1.0, u, {0.0, 1.0}, nullptr, &tr);
  EXPECT_EQ(r.status, IntegrationStatus::kFailure);
  EXPECT_THAT(r.message, HasSubstr("segment 2 of 3"));
  EXPECT_THAT(r.message, HasSubstr("not finite"));
}

TEST(ForwardErrors, InvalidInputsThrow) {
  const DescriptorModel model = Pendulum();
  IntegratorOptions bad;
  bad.rtol = 0.0;
  EXPECT_THAT(InputErrorOf([&] { ForwardIntegrator f(model, bad); }),
              HasSubstr("integrator options: rtol"));

  ForwardIntegrator integrator(model, IntegratorOptions());
  FunctionControl u(1), u2(2);
  const ConsistentState s0 =
      integrator.MakeConsistent(0.0, model.InitialPositions(), model.InitialVelocities(), u);
  Trajectory tr;
  EXPECT_THAT(InputErrorOf([&] { integrator.Solve(s0, 1.0, u, {0.0, 1.5}, nullptr, &tr); }),
              HasSubstr("output times"));
  EXPECT_THAT(InputErrorOf([&] { integrator.Solve(s0, 1.0, u, {0.5, 0.2}, nullptr, &tr); }),
              HasSubstr("non-decreasing"));
  EXPECT_THAT(InputErrorOf([&] { integrator.Solve(s0, 0.0, u, {0.0}, nullptr, &tr); }),
              HasSubstr("time horizon"));
  EXPECT_THAT(InputErrorOf([&] { integrator.Solve(s0, 1.0, u2, {0.0}, nullptr, &tr); }),
              HasSubstr("control"));
  ConsistentState short_state = s0;
  short_state.lambda.resize(1);
  EXPECT_THAT(InputErrorOf([&] { integrator.Solve(short_state, 1.0, u, {0.0}, nullptr, &tr); }),
              HasSubstr("initial state"));
  EXPECT_THAT(InputErrorOf([&] {
                integrator.MakeConsistent(0.0, Eigen::VectorXd::Zero(2),
                                          model.InitialVelocities(), u);
              }),
              HasSubstr("initial state"));
}

TEST(ForwardErrors, FormulationNamesRoundTrip) {
  for (Formulation f : {Formulation::kIndex3, Formulation::kGGL}) {
    Formulation g = f == Formulation::kGGL ? Formulation::kIndex3 : Formulation::kGGL;
    ASSERT_TRUE(ParseFormulation(FormulationName(f), &g));
    EXPECT_EQ(g, f);
  }
  Formulation g = Formulation::kGGL;
  EXPECT_FALSE(ParseFormulation("index2", &g));
  std::string error;
  EXPECT_TRUE(IntegratorOptions().IsValid(&error)) << error;
  IntegratorOptions o;
  o.max_order = 6;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_THAT(error, HasSubstr("max_order"));
}

TEST(ForwardErrors, StatsAdd) {
  IntegratorStats a, b;
  a.steps = 3;
  a.jacobian_evals = 1;
  b.steps = 4;
  b.residual_evals = 7;
  b.nonlinear_conv_fails = 2;
  a.Add(b);
  EXPECT_EQ(a.steps, 7);
  EXPECT_EQ(a.residual_evals, 7);
  EXPECT_EQ(a.jacobian_evals, 1);
  EXPECT_EQ(a.nonlinear_conv_fails, 2);
}

}  // namespace
}  // namespace dae
