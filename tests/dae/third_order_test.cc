// The second-order element derivatives the lifted transcription's exact Hessian is built from
// (Constraint::AddThirdOrder, ForceElement::AddSecondOrder) against central differences of the
// elements' analytic first/second derivatives (which tests/dae/jacobian_test.cc checks).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "dae/linear_constraint.h"
#include "dae/linear_damper.h"
#include "dae/linear_spring.h"
#include "dae/revolute_joint.h"
#include "dae/torsional_spring_damper.h"
#include "dae/translational_joint.h"

namespace dae {
namespace {

// Central differences with step 1e-5 of smooth O(1) functions: truncation ~1e-10, rounding ~1e-11.
constexpr double kStep = 1e-5;
constexpr double kTolerance = 1e-7;

std::mt19937 engine(7);
double Uniform(double lo, double hi) { return std::uniform_real_distribution<>(lo, hi)(engine); }
Eigen::VectorXd Random(int n, double scale) {
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) v[i] = Uniform(-scale, scale);
  return v;
}
Eigen::Vector2d Point() { return Random(2, 1.0); }

// (sum_r w_r hess_r(q)) y: d/dq of it is AddThirdOrder's T.
Eigen::VectorXd HessianTimes(const Constraint& c, const Eigen::VectorXd& q,
                             const Eigen::VectorXd& w, const Eigen::VectorXd& y) {
  ConstraintData d;
  c.Calc(q, &d);
  Eigen::VectorXd out = Eigen::VectorXd::Zero(q.size());
  for (int r = 0; r < c.size(); ++r) out += w[r] * (d.hess[r] * y);
  return out;
}

void ExpectThirdOrder(const Constraint& c) {
  const int n = 3 * static_cast<int>(c.bodies().size());
  for (int draw = 0; draw < 5; ++draw) {
    const Eigen::VectorXd q = Random(n, 2.0), w = Random(c.size(), 1.0), y = Random(n, 1.0);
    Eigen::MatrixXd t = Eigen::MatrixXd::Zero(n, n);
    c.AddThirdOrder(q, w, y, &t);
    Eigen::MatrixXd numeric(n, n);
    for (int k = 0; k < n; ++k) {
      Eigen::VectorXd qp = q, qm = q;
      qp[k] += kStep;
      qm[k] -= kStep;
      numeric.col(k) = (HessianTimes(c, qp, w, y) - HessianTimes(c, qm, w, y)) / (2 * kStep);
    }
    EXPECT_LT((t - numeric).cwiseAbs().maxCoeff(), kTolerance)
        << c.name() << "\nanalytic\n" << t << "\nnumeric\n" << numeric;
    EXPECT_LT((t - t.transpose()).cwiseAbs().maxCoeff(), 1e-12) << c.name();
  }
}

// y^T d_dq and y^T d_dv: the gradients of y^T force, whose derivatives AddSecondOrder returns.
void Gradients(const ForceElement& f, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
               const Eigen::VectorXd& y, Eigen::VectorXd* gq, Eigen::VectorXd* gv) {
  ForceData d;
  f.Calc(q, v, &d);
  *gq = d.d_dq.transpose() * y;
  *gv = d.d_dv.transpose() * y;
}

void ExpectSecondOrder(const ForceElement& f) {
  const int n = 3 * static_cast<int>(f.bodies().size());
  for (int draw = 0; draw < 5; ++draw) {
    const Eigen::VectorXd q = Random(n, 2.0), v = Random(n, 3.0), y = Random(n, 1.0);
    Eigen::MatrixXd hqq = Eigen::MatrixXd::Zero(n, n), hqv = hqq, hvv = hqq;
    f.AddSecondOrder(q, v, y, &hqq, &hqv, &hvv);
    Eigen::MatrixXd nqq(n, n), nqv(n, n), nvv(n, n), nvq(n, n);
    for (int k = 0; k < n; ++k) {
      Eigen::VectorXd gqp, gvp, gqm, gvm;
      Eigen::VectorXd p = q, m = q;
      p[k] += kStep;
      m[k] -= kStep;
      Gradients(f, p, v, y, &gqp, &gvp);
      Gradients(f, m, v, y, &gqm, &gvm);
      nqq.col(k) = (gqp - gqm) / (2 * kStep);
      nvq.col(k) = (gvp - gvm) / (2 * kStep);  // d2/dv dq_k: column k of hqv^T
      p = v;
      m = v;
      p[k] += kStep;
      m[k] -= kStep;
      Gradients(f, q, p, y, &gqp, &gvp);
      Gradients(f, q, m, y, &gqm, &gvm);
      nqv.col(k) = (gqp - gqm) / (2 * kStep);
      nvv.col(k) = (gvp - gvm) / (2 * kStep);
    }
    EXPECT_LT((hqq - nqq).cwiseAbs().maxCoeff(), kTolerance) << f.name() << "\n" << hqq << "\n\n" << nqq;
    EXPECT_LT((hqv - nqv).cwiseAbs().maxCoeff(), kTolerance) << f.name() << "\n" << hqv << "\n\n" << nqv;
    EXPECT_LT((hqv.transpose() - nvq).cwiseAbs().maxCoeff(), kTolerance) << f.name();
    EXPECT_LT((hvv - nvv).cwiseAbs().maxCoeff(), kTolerance) << f.name();
  }
}

TEST(ThirdOrderTest, RevoluteJoint) {
  ExpectThirdOrder(RevoluteJoint("two_bodies", 0, Point(), 1, Point()));
  ExpectThirdOrder(RevoluteJoint("to_ground", 0, Point(), kGround, Point()));
  ExpectThirdOrder(RevoluteJoint("from_ground", kGround, Point(), 0, Point()));
}

TEST(ThirdOrderTest, TranslationalJoint) {
  ExpectThirdOrder(TranslationalJoint("two_bodies", 0, Point(), Point(), 1, Point(), 0.4));
  ExpectThirdOrder(TranslationalJoint("axis_on_ground", kGround, Point(), Point(), 0, Point()));
  ExpectThirdOrder(TranslationalJoint("point_on_ground", 0, Point(), Point(), kGround, Point()));
}

TEST(ThirdOrderTest, LinearConstraint) {
  ExpectThirdOrder(LinearConstraint("mixed", {{1, 0, 1.5}, {0, 2, -0.5}, {1, 1, 3.0}}, 0.7));
}

TEST(ThirdOrderTest, ForceElements) {
  ExpectSecondOrder(LinearSpring("zero_length", 0, Point(), 1, Point(), 7.0));
  ExpectSecondOrder(LinearSpring("rest_length", 0, Point(), 1, Point(), 7.0, 0.8));
  ExpectSecondOrder(LinearSpring("to_ground", 0, Point(), kGround, Point(), 3.0, 0.5));
  ExpectSecondOrder(LinearDamper("two_bodies", 0, Point(), 1, Point(), 2.5));
  ExpectSecondOrder(LinearDamper("to_ground", 0, Point(), kGround, Point(), 2.5));
  ExpectSecondOrder(TorsionalSpringDamper("two_bodies", 0, 1, 4.0, 0.3, 1.5));
}

}  // namespace
}  // namespace dae
