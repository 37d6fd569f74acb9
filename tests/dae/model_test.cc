// DescriptorModel: dimensions, names, constant parts, energies, the multiplier sign conventions
// the catalogue relies on, and the catalogue of input errors.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <functional>
#include <memory>

#include "testing/catalogue_models.h"
#include "common/input_error.h"
#include "dae/linear_constraint.h"
#include "dae/linear_damper.h"
#include "dae/linear_spring.h"
#include "dae/revolute_joint.h"
#include "dae/torsional_spring_damper.h"
#include "dae/translational_joint.h"

namespace dae {
namespace {

constexpr double kClosedForm = 1e-12;  // closed-form values, a few roundings
constexpr double kGravity = 9.81;

using Strings = std::vector<std::string>;

// Solves the augmented system (Suh eq. 4.15) at (q, v, u) for q'' and lambda, densely.
void Accelerations(const DescriptorModel& model, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                   const Eigen::VectorXd& u, Eigen::VectorXd* a, Eigen::VectorXd* lambda) {
  ModelData d = model.CreateData();
  model.CalcDerivatives(q, v, Eigen::VectorXd::Zero(model.nlambda()), u, &d);
  const int n = model.nq(), m = model.nlambda();
  Eigen::MatrixXd k = Eigen::MatrixXd::Zero(n + m, n + m);
  k.topLeftCorner(n, n) = model.mass_diagonal().asDiagonal();
  k.topRightCorner(n, m) = -Eigen::MatrixXd(d.phi_q).transpose();
  k.bottomLeftCorner(m, n) = Eigen::MatrixXd(d.phi_q);
  Eigen::VectorXd rhs(n + m);
  rhs << d.f, -(d.phi_q_v_q * v);
  const Eigen::VectorXd x = k.partialPivLu().solve(rhs);
  *a = x.head(n);
  *lambda = x.tail(m);
}

Body MakeBody(const std::string& name, double mass = 1.0, double inertia = 0.1,
              const Eigen::Vector3d& q0 = Eigen::Vector3d::Zero()) {
  Body b;
  b.name = name;
  b.mass = mass;
  b.inertia = inertia;
  b.q0 = q0;
  return b;
}

std::unique_ptr<RevoluteJoint> Pin(const std::string& name, int body, double l = 1.0) {
  return std::make_unique<RevoluteJoint>(name, body, Eigen::Vector2d(-l, 0.0), kGround,
                                         Eigen::Vector2d::Zero());
}

// Expects an common::InputError from f whose where() is `where` and whose message contains `text`.
void ExpectInputError(const std::function<void()>& f, const std::string& where,
                      const std::string& text) {
  try {
    f();
    ADD_FAILURE() << "no common::InputError (expected one for " << where << ")";
  } catch (const common::InputError& e) {
    EXPECT_EQ(e.where(), where) << e.what();
    EXPECT_NE(std::string(e.what()).find(text), std::string::npos)
        << "message '" << e.what() << "' lacks '" << text << "'";
  }
}

// ------------------------------------------------------------------------------------------------

TEST(ModelTest, PendulumDimensionsNamesAndConstants) {
  const double m = 10.0, l = 1.0;
  const DescriptorModel model = MakePendulum(m, l, -0.5236, 1.0);
  EXPECT_EQ(model.nq(), 3);
  EXPECT_EQ(model.nv(), 3);
  EXPECT_EQ(model.nlambda(), 2);
  EXPECT_EQ(model.nu(), 1);
  EXPECT_EQ(model.num_bodies(), 1);
  EXPECT_EQ(model.num_constraints(), 1);
  EXPECT_EQ(model.FindBody("rod"), 0);
  EXPECT_EQ(model.FindBody("nope"), -1);
  EXPECT_EQ(model.coordinate_names(), (Strings{"rod.x", "rod.y", "rod.theta"}));
  EXPECT_EQ(model.velocity_names(), (Strings{"rod.vx", "rod.vy", "rod.omega"}));
  EXPECT_EQ(model.multiplier_names(), (Strings{"pin.fx", "pin.fy"}));
  EXPECT_EQ(model.input_names(), (Strings{"u"}));
  EXPECT_EQ(model.mass_diagonal(), Eigen::Vector3d(m, m, m * l * l / 3.0));
  EXPECT_EQ(Eigen::MatrixXd(model.input_matrix()), Eigen::MatrixXd(Eigen::Vector3d(0, 0, 1)));

  // f = gravity + B u (no force elements).
  ModelData d = model.CreateData();
  model.Calc(model.InitialPositions(), model.InitialVelocities(), Eigen::VectorXd::Constant(1, 2.5),
             &d);
  EXPECT_LT((d.f - Eigen::Vector3d(0.0, -m * kGravity, 2.5)).norm(), kClosedForm);
}

TEST(ModelTest, InputMatrixWithReactionBodies) {
  DescriptorModel model;
  model.AddBody(MakeBody("a"));
  model.AddBody(MakeBody("b"));
  model.AddInput({"fx", InputKind::kForceX, 1, 0});
  model.AddInput({"fy", InputKind::kForceY, 0, kGround});
  model.AddInput({"tau", InputKind::kTorque, 0, 1});
  model.Finalize();
  Eigen::MatrixXd expected = Eigen::MatrixXd::Zero(6, 3);
  expected(3, 0) = 1.0;
  expected(0, 0) = -1.0;
  expected(1, 1) = 1.0;
  expected(2, 2) = 1.0;
  expected(5, 2) = -1.0;
  EXPECT_EQ(Eigen::MatrixXd(model.input_matrix()), expected);
  EXPECT_EQ(model.input_names(), (Strings{"fx", "fy", "tau"}));
  EXPECT_EQ(model.nlambda(), 0);
}

TEST(ModelTest, PendulumEnergyAndConsistentInitialState) {
  const double m = 10.0, l = 1.0, th = -0.5236, w = 1.0;
  const DescriptorModel model = MakePendulum(m, l, th, w);
  const Eigen::VectorXd q = model.InitialPositions(), v = model.InitialVelocities();
  EXPECT_LT((q - Eigen::Vector3d(l * std::cos(th), l * std::sin(th), th)).norm(), kClosedForm);
  // T = 1/2 (m l^2 + m l^2 / 3) w^2 about the pin; V = m g y.
  EXPECT_NEAR(model.KineticEnergy(v), 2.0 / 3.0 * m * l * l * w * w, kClosedForm);
  EXPECT_NEAR(model.PotentialEnergy(q), m * kGravity * l * std::sin(th), kClosedForm);

  ModelData d = model.CreateData();
  model.CalcDerivatives(q, v, Eigen::VectorXd::Zero(2), Eigen::VectorXd::Zero(1), &d);
  EXPECT_LT(d.phi.norm(), kClosedForm);
  EXPECT_LT((d.phi_q * v).norm(), kClosedForm);
}

// The rod's minimal equation theta'' = -(3 g / 4 l) cos theta + 3 u / (4 m l^2) (Suh eq. 5.14)
// from the descriptor model, and the multipliers as the force of the ground on the rod.
TEST(ModelTest, PendulumAccelerationAndPinForce) {
  const double m = 10.0, l = 1.0, th = -0.5236, w = 1.0, u = 3.0;
  const DescriptorModel model = MakePendulum(m, l, th, w);
  Eigen::VectorXd a, lambda;
  Accelerations(model, model.InitialPositions(), model.InitialVelocities(),
                Eigen::VectorXd::Constant(1, u), &a, &lambda);
  const double alpha = -3.0 * kGravity / (4.0 * l) * std::cos(th) + 3.0 * u / (4.0 * m * l * l);
  EXPECT_NEAR(a[2], alpha, 1e-12);
  // Newton on the rod: m R'' = pin force + (0, -m g), R'' = l (alpha e_perp - w^2 e).
  const Eigen::Vector2d e(std::cos(th), std::sin(th)), e_perp(-std::sin(th), std::cos(th));
  const Eigen::Vector2d force =
      m * l * (alpha * e_perp - w * w * e) + Eigen::Vector2d(0, m * kGravity);
  EXPECT_LT((lambda - force).norm(), 1e-11);
}

TEST(ModelTest, TwoLinkArmGeometryAndHangingReactions) {
  const double l1 = 0.5, l2 = 0.4, th1 = -M_PI / 3, th2 = -M_PI / 6;
  const DescriptorModel model = MakeTwoLinkArm(1.0, l1, 2.0, l2, th1, th2);
  EXPECT_EQ(model.multiplier_names(),
            (Strings{"shoulder.fx", "shoulder.fy", "elbow.fx", "elbow.fy"}));
  EXPECT_EQ(model.input_names(), (Strings{"u1", "u2"}));
  const Eigen::VectorXd q = model.InitialPositions();
  const Eigen::Vector2d e1(std::cos(th1), std::sin(th1));
  EXPECT_NEAR(q.segment<2>(0).norm(), l1, kClosedForm);                    // from the ground pin
  EXPECT_NEAR((q.segment<2>(3) - 2.0 * l1 * e1).norm(), l2, kClosedForm);  // from the elbow
  EXPECT_EQ(q[2], th1);
  EXPECT_EQ(q[5], th2);
  EXPECT_EQ(model.InitialVelocities().norm(), 0.0);
  ModelData d = model.CreateData();
  model.Calc(q, model.InitialVelocities(), Eigen::Vector2d::Zero(), &d);
  EXPECT_LT(d.phi.norm(), kClosedForm);

  // Hanging straight down at rest: the ground carries both weights, link 2 pulls link 1 down.
  const DescriptorModel hanging = MakeTwoLinkArm(1.0, l1, 2.0, l2, -M_PI / 2, -M_PI / 2);
  Eigen::VectorXd a, lambda;
  Accelerations(hanging, hanging.InitialPositions(), hanging.InitialVelocities(),
                Eigen::Vector2d::Zero(), &a, &lambda);
  EXPECT_LT(a.norm(), 1e-12);
  EXPECT_LT((lambda - Eigen::Vector4d(0.0, 3.0 * kGravity, 0.0, -2.0 * kGravity)).norm(), 1e-11);
}

TEST(ModelTest, ChainGeometry) {
  const int n = 5;
  const double l = 0.25, th = -M_PI / 2 + 0.3;
  const DescriptorModel model = MakeChain(n);
  EXPECT_EQ(model.nq(), 3 * n);
  EXPECT_EQ(model.nlambda(), 2 * n);
  EXPECT_EQ(model.nu(), n);
  EXPECT_EQ(model.multiplier_names()[2 * n - 1], "joint5.fy");
  EXPECT_EQ(model.input_names()[n - 1], "u5");
  const Eigen::VectorXd q = model.InitialPositions();
  const Eigen::Vector2d e(std::cos(th), std::sin(th));
  Eigen::Vector2d pin = Eigen::Vector2d::Zero();  // proximal pin of link k
  for (int k = 0; k < n; ++k) {
    EXPECT_EQ(model.body(k).name, "link" + std::to_string(k + 1));
    EXPECT_EQ(model.mass_diagonal()[3 * k], 1.0);
    EXPECT_NEAR(model.mass_diagonal()[3 * k + 2], l * l / 3.0, kClosedForm);
    EXPECT_EQ(q[3 * k + 2], th);
    EXPECT_NEAR((q.segment<2>(3 * k) - pin).norm(), l, kClosedForm);
    EXPECT_LT((q.segment<2>(3 * k) - pin - l * e).norm(), kClosedForm);
    pin += 2.0 * l * e;
  }
  ModelData d = model.CreateData();
  model.Calc(q, model.InitialVelocities(), Eigen::VectorXd::Zero(n), &d);
  EXPECT_LT(d.phi.norm(), kClosedForm);
  EXPECT_THROW(MakeChain(0), common::InputError);
}

// SM: Suh's equations with tie.f = -Suh's lambda, the guides carrying the weights.
TEST(ModelTest, SlidingMassesEquationsEnergyAndReactions) {
  const double m1 = 10, k1 = 20, m2 = 5, k2 = 10, x0 = 1, v0 = 2, u = 1.5;
  const DescriptorModel model = MakeSlidingMasses(m1, k1, m2, k2, x0, v0);
  EXPECT_EQ(model.multiplier_names(),
            (Strings{"guide1.fn", "guide1.m", "guide2.fn", "guide2.m", "tie.f"}));
  const Eigen::VectorXd q = model.InitialPositions(), v = model.InitialVelocities();
  EXPECT_NEAR(model.KineticEnergy(v), 0.5 * (m1 + m2) * v0 * v0, kClosedForm);
  EXPECT_NEAR(model.PotentialEnergy(q), 0.5 * (k1 + k2) * x0 * x0, kClosedForm);

  Eigen::VectorXd a, lambda;
  Accelerations(model, q, v, Eigen::VectorXd::Constant(1, u), &a, &lambda);
  const double acc = (u - (k1 + k2) * x0) / (m1 + m2);
  EXPECT_NEAR(a[0], acc, 1e-12);
  EXPECT_NEAR(a[3], acc, 1e-12);
  EXPECT_LT(a.segment<2>(1).norm() + a.segment<2>(4).norm(), 1e-12);
  const double tie = m1 * acc + k1 * x0 - u;  // m1 x1'' = -k1 x1 + u + tie.f
  Eigen::VectorXd expected(5);
  expected << m1 * kGravity, 0.0, m2 * kGravity, 0.0, tie;
  EXPECT_LT((lambda - expected).norm(), 1e-11) << lambda.transpose();
  EXPECT_NEAR(tie, -(m2 * acc + k2 * x0), 1e-12);
}

// f at rest is minus the gradient of the potential (gravity, springs), and dampers add nothing.
TEST(ModelTest, ForcesAtRestDeriveFromThePotential) {
  DescriptorModel model;
  model.AddBody(MakeBody("a", 2.0, 0.3, {0.2, -0.5, 0.4}));
  model.AddBody(MakeBody("b", 1.0, 0.2, {1.0, -1.0, -0.3}));
  model.AddForceElement(std::make_unique<LinearSpring>("s0", 0, Eigen::Vector2d(0.1, 0.2), kGround,
                                                       Eigen::Vector2d(0.0, 1.0), 4.0));
  model.AddForceElement(std::make_unique<LinearSpring>("s1", 0, Eigen::Vector2d(0.3, 0.0), 1,
                                                       Eigen::Vector2d(-0.2, 0.1), 6.0, 0.5));
  model.AddForceElement(std::make_unique<TorsionalSpringDamper>("t", 0, 1, 3.0, 0.2, 1.0));
  model.AddForceElement(std::make_unique<LinearDamper>("d", 0, Eigen::Vector2d::Zero(), 1,
                                                       Eigen::Vector2d::Zero(), 2.0));
  model.Finalize();
  const Eigen::VectorXd q = model.InitialPositions();
  ModelData d = model.CreateData();
  model.Calc(q, Eigen::VectorXd::Zero(6), Eigen::VectorXd::Zero(0), &d);
  Eigen::VectorXd gradient(6);
  const double h = 1e-5;
  for (int i = 0; i < 6; ++i) {
    Eigen::VectorXd qp = q, qm = q;
    qp[i] += h;
    qm[i] -= h;
    gradient[i] = (model.PotentialEnergy(qp) - model.PotentialEnergy(qm)) / (2 * h);
  }
  EXPECT_LT((d.f + gradient).norm(), 1e-8 * d.f.norm());
}

// A point-to-point damper dissipates: v^T f_damper = -c |w|^2 <= 0, w the relative point velocity.
TEST(ModelTest, DamperDissipates) {
  LinearDamper damper("d", 0, Eigen::Vector2d(0.3, 0.1), 1, Eigen::Vector2d(-0.2, 0.4), 2.0);
  Eigen::VectorXd ql(6), vl(6);
  ql << 0.1, 0.2, 0.7, -0.4, 0.3, -1.1;
  vl << 1.0, -2.0, 0.5, 0.3, 0.8, -1.5;
  ForceData f;
  damper.Calc(ql, vl, &f);
  auto point_velocity = [&](int o, const Eigen::Vector2d& s) {
    return Eigen::Vector2d(vl.segment<2>(o) + RotationDerivative(ql[o + 2]) * s * vl[o + 2]);
  };
  const Eigen::Vector2d w =
      point_velocity(0, Eigen::Vector2d(0.3, 0.1)) - point_velocity(3, Eigen::Vector2d(-0.2, 0.4));
  EXPECT_NEAR(vl.dot(f.force), -2.0 * w.squaredNorm(), 1e-12);
}

// The translational joint's first row is the signed distance of p_j from the axis (unit normal),
// whatever the length of the given direction.
TEST(ModelTest, TranslationalJointMeasuresDistanceFromTheAxis) {
  TranslationalJoint joint("t", 0, Eigen::Vector2d(0.5, 0.0), Eigen::Vector2d(3.0, 0.0), kGround,
                           Eigen::Vector2d(2.0, 1.0), 0.25);
  Eigen::VectorXd ql(3);
  ql << 0.0, 0.0,
      M_PI / 2;  // axis along world +y through (0, 0.5); normal = A(pi/2) (0, 1) = (-1, 0)
  ConstraintData d;
  joint.Calc(ql, &d);
  EXPECT_NEAR(d.phi[0], -2.0, kClosedForm);
  EXPECT_NEAR(d.phi[1], M_PI / 2 - 0.25, kClosedForm);
  EXPECT_EQ(joint.multiplier_suffixes(), (Strings{"fn", "m"}));
}

// ------------------------------------------------------------------------------------------------
// Error catalogue

TEST(ModelErrorTest, NonPositiveOrNaNMassOrInertia) {
  auto finalize_with = [](double mass, double inertia) {
    return [=] {
      DescriptorModel model;
      model.AddBody(MakeBody("rod", mass, inertia));
      model.Finalize();
    };
  };
  try {
    finalize_with(-1.0, 1.0)();
    ADD_FAILURE() << "no common::InputError";
  } catch (const common::InputError& e) {
    EXPECT_STREQ(e.what(), "body 'rod': mass must be positive, got -1");
  }
  ExpectInputError(finalize_with(0.0, 1.0), "body 'rod'", "mass must be positive");
  ExpectInputError(finalize_with(NAN, 1.0), "body 'rod'", "mass must be positive, got nan");
  ExpectInputError(finalize_with(1.0, 0.0), "body 'rod'", "inertia must be positive");
  ExpectInputError(finalize_with(1.0, -2.0), "body 'rod'", "inertia must be positive, got -2");
  ExpectInputError(finalize_with(1.0, NAN), "body 'rod'", "inertia must be positive");
  ExpectInputError(finalize_with(1.0, INFINITY), "body 'rod'", "inertia must be positive");
}

TEST(ModelErrorTest, DuplicateNames) {
  ExpectInputError(
      [] {
        DescriptorModel model;
        model.AddBody(MakeBody("a"));
        model.AddBody(MakeBody("a"));
        model.Finalize();
      },
      "body 'a'", "duplicate body name");
  ExpectInputError(
      [] {
        DescriptorModel model;
        model.AddBody(MakeBody("a"));
        model.AddBody(MakeBody("b"));
        model.AddConstraint(Pin("pin", 0));
        model.AddConstraint(Pin("pin", 1));
        model.Finalize();
      },
      "joint 'pin'", "duplicate joint name");
  ExpectInputError(
      [] {
        DescriptorModel model;
        model.AddBody(MakeBody("a"));
        model.AddForceElement(std::make_unique<TorsionalSpringDamper>("k", 0, kGround, 1.0));
        model.AddForceElement(std::make_unique<TorsionalSpringDamper>("k", 0, kGround, 2.0));
        model.Finalize();
      },
      "force 'k'", "duplicate force element name");
  ExpectInputError(
      [] {
        DescriptorModel model;
        model.AddBody(MakeBody("a"));
        model.AddInput({"u", InputKind::kTorque, 0, kGround});
        model.AddInput({"u", InputKind::kForceX, 0, kGround});
        model.Finalize();
      },
      "input 'u'", "duplicate input name");
}

TEST(ModelErrorTest, UnknownBodyIndex) {
  ExpectInputError(
      [] {
        DescriptorModel model;
        model.AddBody(MakeBody("a"));
        model.AddConstraint(std::make_unique<RevoluteJoint>("pin", 0, Eigen::Vector2d::Zero(), 3,
                                                            Eigen::Vector2d::Zero()));
        model.Finalize();
      },
      "joint 'pin'", "unknown body index 3");
  ExpectInputError(
      [] {
        DescriptorModel model;
        model.AddBody(MakeBody("a"));
        model.AddForceElement(std::make_unique<LinearSpring>("spring", -2, Eigen::Vector2d::Zero(),
                                                             0, Eigen::Vector2d::Zero(), 1.0));
        model.Finalize();
      },
      "force 'spring'", "unknown body index -2");
  ExpectInputError(
      [] {
        DescriptorModel model;
        model.AddBody(MakeBody("a"));
        model.AddInput({"u", InputKind::kTorque, 1, kGround});
        model.Finalize();
      },
      "input 'u'", "unknown body index 1");
  ExpectInputError(
      [] {
        DescriptorModel model;
        model.AddBody(MakeBody("a"));
        model.AddInput({"u", InputKind::kTorque, kGround, 0});
        model.Finalize();
      },
      "input 'u'", "unknown body index -1");
  ExpectInputError(
      [] {
        DescriptorModel model;
        model.AddBody(MakeBody("a"));
        model.AddConstraint(std::make_unique<RevoluteJoint>("self", 0, Eigen::Vector2d::Zero(), 0,
                                                            Eigen::Vector2d(1.0, 0.0)));
        model.Finalize();
      },
      "joint 'self'", "connects body 'a' to itself");
}

TEST(ModelErrorTest, NoBodies) {
  ExpectInputError([] { DescriptorModel().Finalize(); }, "model", "at least one body");
}

// The same pin twice: the second one's rows depend on the first's.
TEST(ModelErrorTest, RedundantJointIsNamed) {
  ExpectInputError(
      [] {
        DescriptorModel model;
        model.AddBody(MakeBody("rod", 1.0, 0.1, {1.0, 0.0, 0.0}));
        model.AddBody(MakeBody("other", 1.0, 0.1, {5.0, 0.0, 0.0}));
        model.AddConstraint(Pin("pin", 0));
        model.AddConstraint(Pin("hold", 1));
        model.AddConstraint(Pin("pin2", 0));
        model.Finalize();
      },
      "joint 'pin2'", "constraint rows are redundant with earlier joints (rank 4 of 6");
  // A linear constraint whose single row is zero is dependent on its own.
  ExpectInputError(
      [] {
        DescriptorModel model;
        model.AddBody(MakeBody("a"));
        model.AddConstraint(std::make_unique<LinearConstraint>(
            "zero", std::vector<LinearTerm>{{0, 0, 1.0}, {0, 0, -1.0}}));
        model.Finalize();
      },
      "joint 'zero'", "own constraint rows are linearly dependent");
}

TEST(ModelErrorTest, MoreConstraintsThanCoordinates) {
  ExpectInputError(
      [] {
        DescriptorModel model;
        model.AddBody(MakeBody("rod"));
        model.AddConstraint(Pin("pin", 0));
        model.AddConstraint(Pin("extra", 0, 0.5));
        model.Finalize();
      },
      "joint 'extra'",
      "more constraint equations than coordinates (4 equations up to this joint, 3 coordinates)");
}

TEST(ModelErrorTest, ElementParameters) {
  ExpectInputError(
      [] {
        TranslationalJoint("t", 0, Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero(), kGround,
                           Eigen::Vector2d::Zero());
      },
      "joint 't'", "axis direction must be non-zero");
  ExpectInputError(
      [] {
        LinearConstraint("c", {{0, 3, 1.0}});
      },
      "joint 'c'", "coordinate must be 0 (x), 1 (y) or 2 (theta), got 3");
  ExpectInputError([] { LinearConstraint("c", {}); }, "joint 'c'", "at least one term");
  ExpectInputError(
      [] {
        LinearSpring("s", 0, Eigen::Vector2d::Zero(), kGround, Eigen::Vector2d::Zero(), 1.0, -0.5);
      },
      "force 's'", "rest length must be finite and non-negative");
  ExpectInputError(
      [] { LinearSpring("s", 0, Eigen::Vector2d::Zero(), kGround, Eigen::Vector2d::Zero(), NAN); },
      "force 's'", "stiffness must be finite and non-negative");
  ExpectInputError(
      [] { LinearDamper("d", 0, Eigen::Vector2d::Zero(), 1, Eigen::Vector2d::Zero(), -1.0); },
      "force 'd'", "damping must be finite and non-negative");
  ExpectInputError([] { TorsionalSpringDamper("t", 0, 1, 1.0, 0.0, -3.0); }, "force 't'",
                   "damping must be finite and non-negative");
}

TEST(ModelErrorTest, UseBeforeAndAfterFinalize) {
  DescriptorModel model;
  model.AddBody(MakeBody("a"));
  EXPECT_THROW(model.CreateData(), common::InputError);
  EXPECT_THROW(model.mass_diagonal(), common::InputError);
  model.Finalize();
  EXPECT_THROW(model.AddBody(MakeBody("b")), common::InputError);
  EXPECT_THROW(model.Finalize(), common::InputError);
  ModelData d = model.CreateData();
  ExpectInputError(
      [&] {
        model.Calc(Eigen::VectorXd::Zero(2), Eigen::VectorXd::Zero(3), Eigen::VectorXd::Zero(0),
                   &d);
      },
      "DescriptorModel", "q has size 2, expected 3");
  ModelData foreign = MakeChain(2).CreateData();
  ExpectInputError(
      [&] {
        model.Calc(Eigen::VectorXd::Zero(3), Eigen::VectorXd::Zero(3), Eigen::VectorXd::Zero(0),
                   &foreign);
      },
      "DescriptorModel", "ModelData does not belong to this model");
}

}  // namespace
}  // namespace dae
