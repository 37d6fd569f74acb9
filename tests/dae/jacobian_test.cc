// Analytic derivatives of every joint and force element, and of the assembled model, against
// Richardson-extrapolated central differences (dae/derivative_checker.h).
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>

#include "testing/catalogue_models.h"
#include "dae/derivative_checker.h"
#include "dae/linear_constraint.h"
#include "dae/linear_damper.h"
#include "dae/linear_spring.h"
#include "dae/revolute_joint.h"
#include "dae/torsional_spring_damper.h"
#include "dae/translational_joint.h"

namespace dae {
namespace {

// A sign or factor mistake shows as O(1); the finite differences are good to ~1e-10.
constexpr double kDerivativeTolerance = 1e-7;
constexpr int kDraws = 6;

class Random {
 public:
  explicit Random(unsigned seed) : engine_(seed) {}
  double Uniform(double lo, double hi) { return std::uniform_real_distribution<>(lo, hi)(engine_); }
  // Local coordinates: positions in [-2, 2], angles in [-pi, pi].
  Eigen::VectorXd Coordinates(int n) {
    Eigen::VectorXd q(n);
    for (int i = 0; i < n; ++i) q[i] = i % 3 == 2 ? Uniform(-M_PI, M_PI) : Uniform(-2.0, 2.0);
    return q;
  }
  Eigen::VectorXd Vector(int n, double scale) {
    Eigen::VectorXd v(n);
    for (int i = 0; i < n; ++i) v[i] = Uniform(-scale, scale);
    return v;
  }
  Eigen::Vector2d Point() { return {Uniform(-1.0, 1.0), Uniform(-1.0, 1.0)}; }

 private:
  std::mt19937 engine_;
};

void ExpectConstraintDerivatives(const Constraint& c, Random* rng) {
  const int n = 3 * static_cast<int>(c.bodies().size());
  for (int draw = 0; draw < kDraws; ++draw) {
    const DerivativeCheckResult r = CheckConstraintDerivatives(c, rng->Coordinates(n));
    EXPECT_LT(r.max_error, kDerivativeTolerance) << c.name() << ", draw " << draw << "\n" << r.log;
    EXPECT_EQ(r.blocks.size(), 1 + 2 * static_cast<size_t>(c.size()));
  }
}

void ExpectForceDerivatives(const ForceElement& f, Random* rng) {
  const int n = 3 * static_cast<int>(f.bodies().size());
  for (int draw = 0; draw < kDraws; ++draw) {
    const DerivativeCheckResult r =
        CheckForceDerivatives(f, rng->Coordinates(n), rng->Vector(n, 3.0));
    EXPECT_LT(r.max_error, kDerivativeTolerance) << f.name() << ", draw " << draw << "\n" << r.log;
  }
}

TEST(JacobianTest, RevoluteJoint) {
  Random rng(11);
  ExpectConstraintDerivatives(RevoluteJoint("two_bodies", 0, rng.Point(), 1, rng.Point()), &rng);
  ExpectConstraintDerivatives(RevoluteJoint("to_ground", 0, rng.Point(), kGround, rng.Point()),
                              &rng);
  ExpectConstraintDerivatives(RevoluteJoint("from_ground", kGround, rng.Point(), 0, rng.Point()),
                              &rng);
}

TEST(JacobianTest, TranslationalJoint) {
  Random rng(12);
  ExpectConstraintDerivatives(
      TranslationalJoint("two_bodies", 0, rng.Point(), rng.Point(), 1, rng.Point(), 0.4), &rng);
  ExpectConstraintDerivatives(
      TranslationalJoint("axis_on_ground", kGround, rng.Point(), rng.Point(), 0, rng.Point()),
      &rng);
  ExpectConstraintDerivatives(TranslationalJoint("point_on_ground", 0, rng.Point(), rng.Point(),
                                                 kGround, rng.Point(), -1.0),
                              &rng);
}

TEST(JacobianTest, LinearConstraint) {
  Random rng(13);
  ExpectConstraintDerivatives(
      LinearConstraint("mixed", {{2, 0, 1.5}, {0, 2, -0.5}, {2, 0, 0.25}, {0, 1, 3.0}}, 0.7), &rng);
}

TEST(JacobianTest, LinearSpring) {
  Random rng(14);
  ExpectForceDerivatives(LinearSpring("zero_length", 0, rng.Point(), 1, rng.Point(), 7.0), &rng);
  ExpectForceDerivatives(LinearSpring("rest_length", 0, rng.Point(), 1, rng.Point(), 7.0, 0.8),
                         &rng);
  ExpectForceDerivatives(LinearSpring("to_ground", 0, rng.Point(), kGround, rng.Point(), 3.0, 0.5),
                         &rng);
  ExpectForceDerivatives(LinearSpring("from_ground", kGround, rng.Point(), 0, rng.Point(), 3.0),
                         &rng);
}

TEST(JacobianTest, LinearDamper) {
  Random rng(15);
  ExpectForceDerivatives(LinearDamper("two_bodies", 0, rng.Point(), 1, rng.Point(), 2.5), &rng);
  ExpectForceDerivatives(LinearDamper("to_ground", 0, rng.Point(), kGround, rng.Point(), 2.5),
                         &rng);
}

TEST(JacobianTest, TorsionalSpringDamper) {
  Random rng(16);
  ExpectForceDerivatives(TorsionalSpringDamper("two_bodies", 0, 1, 4.0, 0.3, 1.5), &rng);
  ExpectForceDerivatives(TorsionalSpringDamper("to_ground", 0, kGround, 4.0, -0.3, 1.5), &rng);
}

// The checker itself must see a wrong derivative and name it.
class WrongJacobian : public Constraint {
 public:
  WrongJacobian() : Constraint("wrong") {}
  int size() const override { return 1; }
  std::vector<int> bodies() const override { return {0}; }
  std::vector<std::string> multiplier_suffixes() const override { return {"f"}; }
  void Calc(const Eigen::VectorXd& ql, ConstraintData* d) const override {
    d->phi = Eigen::VectorXd::Constant(1, std::sin(ql[2]) + ql[0]);
    d->jac = Eigen::RowVector3d(1.0, 0.0, 1.01 * std::cos(ql[2]));  // 1 % off
    d->hess.assign(1, Eigen::Matrix3d::Zero());
    d->hess[0](2, 2) = -std::sin(ql[2]);
  }
  void AddThirdOrder(const Eigen::VectorXd& ql, const Eigen::VectorXd& w, const Eigen::VectorXd& y,
                     Eigen::MatrixXd* out) const override {
    (*out)(2, 2) -= w[0] * std::cos(ql[2]) * y[2];
  }
};

TEST(JacobianTest, CheckerReportsAWrongEntry) {
  const DerivativeCheckResult r =
      CheckConstraintDerivatives(WrongJacobian(), Eigen::Vector3d(0.1, 0.2, 0.3));
  EXPECT_GT(r.max_error, 5e-3);
  ASSERT_NE(r.worst(), nullptr);
  EXPECT_EQ(r.worst()->block, "jac");
  EXPECT_EQ(r.worst()->col, 2);
  EXPECT_NE(r.log.find("body0.theta"), std::string::npos) << r.log;
  // The worst entry is the 1 % factor itself.
  EXPECT_NEAR(r.worst()->analytic / r.worst()->numeric, 1.01, 1e-8);
}

// Three bodies, every joint and force element type, every input kind (one with a reaction body).
DescriptorModel MixedModel() {
  DescriptorModel model;
  const double masses[3] = {2.0, 1.5, 0.7};
  Eigen::Vector3d q0[3] = {{0.3, -0.4, 0.2}, {0.9, -0.1, -0.5}, {1.4, 0.6, 0.8}};
  for (int b = 0; b < 3; ++b) {
    Body body;
    body.name = "b" + std::to_string(b);
    body.mass = masses[b];
    body.inertia = 0.1 * (b + 1);
    body.q0 = q0[b];
    model.AddBody(body);
  }
  model.AddConstraint(std::make_unique<RevoluteJoint>("rev_ground", 0, Eigen::Vector2d(-0.3, 0.1),
                                                      kGround, Eigen::Vector2d(0.1, -0.2)));
  model.AddConstraint(std::make_unique<RevoluteJoint>("rev", 0, Eigen::Vector2d(0.4, 0.0), 1,
                                                      Eigen::Vector2d(-0.2, 0.1)));
  model.AddConstraint(std::make_unique<TranslationalJoint>("slider", 1, Eigen::Vector2d(0.1, 0.2),
                                                           Eigen::Vector2d(1.0, 0.5), 2,
                                                           Eigen::Vector2d(-0.1, 0.3), 0.2));
  model.AddConstraint(std::make_unique<LinearConstraint>(
      "lin", std::vector<LinearTerm>{{2, 1, 1.0}, {0, 0, -0.5}}, 0.1));
  model.AddForceElement(std::make_unique<LinearSpring>("spring0", 2, Eigen::Vector2d(0.2, 0.1),
                                                       kGround, Eigen::Vector2d(1.0, 1.0), 5.0));
  model.AddForceElement(std::make_unique<LinearSpring>("spring1", 0, Eigen::Vector2d(0.1, 0.0), 2,
                                                       Eigen::Vector2d(0.0, -0.1), 3.0, 0.6));
  model.AddForceElement(std::make_unique<LinearDamper>("damper", 1, Eigen::Vector2d(0.3, 0.0), 2,
                                                       Eigen::Vector2d(0.0, 0.2), 1.2));
  model.AddForceElement(std::make_unique<TorsionalSpringDamper>("torsion", 0, 1, 2.0, 0.1, 0.4));
  model.AddInput({"fx2", InputKind::kForceX, 2, 0});
  model.AddInput({"fy1", InputKind::kForceY, 1, kGround});
  model.AddInput({"tau0", InputKind::kTorque, 0, kGround});
  model.Finalize();
  return model;
}

void ExpectModelDerivatives(const DescriptorModel& model, Random* rng, const std::string& what) {
  for (int draw = 0; draw < kDraws; ++draw) {
    const DerivativeCheckResult r =
        CheckModelDerivatives(model, rng->Coordinates(model.nq()), rng->Vector(model.nv(), 3.0),
                              rng->Vector(model.nlambda(), 5.0), rng->Vector(model.nu(), 2.0));
    EXPECT_LT(r.max_error, kDerivativeTolerance) << what << ", draw " << draw << "\n" << r.log;
    EXPECT_EQ(r.blocks.size(), 6u);
  }
}

TEST(JacobianTest, MixedModel) {
  Random rng(21);
  const DescriptorModel model = MixedModel();
  ASSERT_EQ(model.nq(), 9);
  ASSERT_EQ(model.nlambda(), 7);
  ExpectModelDerivatives(model, &rng, "mixed model");
}

TEST(JacobianTest, CatalogueModels) {
  Random rng(22);
  ExpectModelDerivatives(MakePendulum(10.0, 1.0, -0.5236, 1.0), &rng, "PD");
  ExpectModelDerivatives(MakeTwoLinkArm(1.0, 0.5, 1.0, 0.5, -M_PI / 3, -M_PI / 6), &rng, "MP");
  ExpectModelDerivatives(MakeSlidingMasses(10.0, 20.0, 5.0, 10.0, 1.0, 2.0), &rng, "SM");
  ExpectModelDerivatives(MakeChain(4), &rng, "CH-4");
}

// PhiTransposeTimesQ is the same assembly as phiT_lambda_q, for any weights.
TEST(JacobianTest, PhiTransposeTimesQMatchesCalcDerivatives) {
  Random rng(23);
  const DescriptorModel model = MixedModel();
  ModelData data = model.CreateData();
  const Eigen::VectorXd q = rng.Coordinates(model.nq()), v = rng.Vector(model.nv(), 1.0),
                        w = rng.Vector(model.nlambda(), 3.0), u = rng.Vector(model.nu(), 1.0);
  model.CalcDerivatives(q, v, w, u, &data);
  SparseMatrix out;  // empty: gets the pattern
  model.PhiTransposeTimesQ(q, w, &data, &out);
  ASSERT_EQ(out.nonZeros(), data.phiT_lambda_q.nonZeros());
  EXPECT_EQ((Eigen::MatrixXd(out) - Eigen::MatrixXd(data.phiT_lambda_q)).norm(), 0.0);
  // Linear in w.
  SparseMatrix twice = out;
  model.PhiTransposeTimesQ(q, 2.0 * w, &data, &twice);
  EXPECT_LT((Eigen::MatrixXd(twice) - 2.0 * Eigen::MatrixXd(out)).norm(),
            1e-14 * Eigen::MatrixXd(out).norm());
}

// The sparsity patterns are those of CreateData on every call, whatever the values.
TEST(JacobianTest, PatternsAreFixed) {
  Random rng(24);
  const DescriptorModel model = MixedModel();
  const ModelData fresh = model.CreateData();
  ModelData data = model.CreateData();
  auto same_pattern = [](const SparseMatrix& a, const SparseMatrix& b) {
    return a.rows() == b.rows() && a.cols() == b.cols() && a.nonZeros() == b.nonZeros() &&
           a.isCompressed() &&
           std::equal(a.outerIndexPtr(), a.outerIndexPtr() + a.cols() + 1, b.outerIndexPtr()) &&
           std::equal(a.innerIndexPtr(), a.innerIndexPtr() + a.nonZeros(), b.innerIndexPtr());
  };
  const double* values = data.phi_q.valuePtr();
  for (int draw = 0; draw < 3; ++draw) {
    // Zero velocities and multipliers: numerically zero blocks must keep their entries.
    const bool zero = draw == 0;
    model.CalcDerivatives(
        rng.Coordinates(model.nq()),
        zero ? Eigen::VectorXd::Zero(model.nv()) : rng.Vector(model.nv(), 1.0),
        zero ? Eigen::VectorXd::Zero(model.nlambda()) : rng.Vector(model.nlambda(), 1.0),
        rng.Vector(model.nu(), 1.0), &data);
    EXPECT_TRUE(same_pattern(data.phi_q, fresh.phi_q));
    EXPECT_TRUE(same_pattern(data.phi_q_v_q, fresh.phi_q));
    EXPECT_TRUE(same_pattern(data.phiT_lambda_q, fresh.phiT_lambda_q));
    EXPECT_TRUE(same_pattern(data.f_q, fresh.f_q));
    EXPECT_TRUE(same_pattern(data.f_v, fresh.f_q));
    EXPECT_EQ(data.phi_q.valuePtr(), values);  // values are written in place
  }
  // Each joint touches at most two bodies: 3 columns per body it touches, per row.
  EXPECT_EQ(fresh.phi_q.nonZeros(), 2 * 3 + 2 * 6 + 2 * 6 + 1 * 6);
}

}  // namespace
}  // namespace dae
