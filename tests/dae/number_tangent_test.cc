// The elements' derivatives with respect to their own data (CalcNumberTangent, the parameter
// sensitivities of docs/free-time-and-codesign.md §2) against central differences of the
// element rebuilt with its numbers moved, for every element type that has numbers, with two
// bodies and with the ground on one side.
#include <functional>
#include <memory>

#include <gtest/gtest.h>

#include "dae/body.h"
#include "dae/linear_constraint.h"
#include "dae/linear_damper.h"
#include "dae/linear_spring.h"
#include "dae/revolute_joint.h"
#include "dae/torsional_spring_damper.h"

namespace dae {
namespace {

constexpr double kStep = 1e-6;

Eigen::VectorXd Local(int bodies) {
  Eigen::VectorXd ql(3 * bodies);
  for (int i = 0; i < ql.size(); ++i) ql[i] = 0.3 + 0.7 * std::sin(1.3 * i + 0.4);
  return ql;
}

Eigen::VectorXd Direction(int n) {
  Eigen::VectorXd d(n);
  for (int i = 0; i < n; ++i) d[i] = 0.5 + std::cos(2.1 * i);
  return d;
}

// A constraint built from its numbers.
using ConstraintMaker = std::function<std::unique_ptr<Constraint>(const Eigen::VectorXd&)>;
using ForceMaker = std::function<std::unique_ptr<ForceElement>(const Eigen::VectorXd&)>;

void CheckConstraint(const ConstraintMaker& make, const Eigen::VectorXd& numbers, int bodies) {
  const Eigen::VectorXd ql = Local(bodies), d = Direction(numbers.size());
  const auto element = make(numbers);
  ASSERT_EQ(element->num_numbers(), numbers.size());
  Eigen::VectorXd dphi;
  Eigen::MatrixXd djac;
  element->CalcNumberTangent(ql, d, &dphi, &djac);
  ConstraintData plus, minus;
  make(numbers + kStep * d)->Calc(ql, &plus);
  make(numbers - kStep * d)->Calc(ql, &minus);
  const Eigen::VectorXd fd_phi = (plus.phi - minus.phi) / (2 * kStep);
  const Eigen::MatrixXd fd_jac = (plus.jac - minus.jac) / (2 * kStep);
  EXPECT_LT((dphi - fd_phi).lpNorm<Eigen::Infinity>(), 1e-8) << dphi.transpose() << "\n" << fd_phi.transpose();
  EXPECT_LT((djac - fd_jac).lpNorm<Eigen::Infinity>(), 1e-8) << djac << "\n" << fd_jac;
  EXPECT_GT(fd_phi.lpNorm<Eigen::Infinity>() + fd_jac.lpNorm<Eigen::Infinity>(), 1e-3);
}

// keep_last: the last number held (a rest length of 0 cannot move both ways).
void CheckForce(const ForceMaker& make, const Eigen::VectorXd& numbers, int bodies,
                bool keep_last = false) {
  const Eigen::VectorXd ql = Local(bodies), vl = Local(bodies).reverse();
  Eigen::VectorXd d = Direction(numbers.size());
  if (keep_last) d[d.size() - 1] = 0.0;
  const auto element = make(numbers);
  ASSERT_EQ(element->num_numbers(), numbers.size());
  Eigen::VectorXd dforce;
  element->CalcNumberTangent(ql, vl, d, &dforce);
  ForceData plus, minus;
  make(numbers + kStep * d)->Calc(ql, vl, &plus);
  make(numbers - kStep * d)->Calc(ql, vl, &minus);
  const Eigen::VectorXd fd = (plus.force - minus.force) / (2 * kStep);
  EXPECT_LT((dforce - fd).lpNorm<Eigen::Infinity>(), 1e-7) << dforce.transpose() << "\n" << fd.transpose();
  EXPECT_GT(fd.lpNorm<Eigen::Infinity>(), 1e-3);
}

TEST(NumberTangent, RevoluteJoint) {
  const Eigen::VectorXd n = (Eigen::VectorXd(4) << -0.5, 0.1, 0.4, -0.2).finished();
  for (int other : {1, kGround}) {
    CheckConstraint([other](const Eigen::VectorXd& x) {
      return std::make_unique<RevoluteJoint>("pin", 0, x.segment<2>(0), other, x.segment<2>(2));
    }, n, other == kGround ? 1 : 2);
  }
}

TEST(NumberTangent, LinearConstraint) {
  const Eigen::VectorXd n = (Eigen::VectorXd(4) << 1.0, -2.0, 0.5, 0.3).finished();
  CheckConstraint([](const Eigen::VectorXd& x) {
    return std::make_unique<LinearConstraint>(
        "tie", std::vector<LinearTerm>{{0, 0, x[0]}, {1, 2, x[1]}, {0, 0, x[2]}}, x[3]);
  }, n, 2);
}

TEST(NumberTangent, LinearSpring) {
  for (double rest : {0.0, 0.3}) {
    const Eigen::VectorXd n = (Eigen::VectorXd(6) << 0.2, -0.1, -0.3, 0.05, 40.0, rest).finished();
    for (int other : {1, kGround}) {
      CheckForce([other](const Eigen::VectorXd& x) {
        return std::make_unique<LinearSpring>("spring", 0, x.segment<2>(0), other,
                                              x.segment<2>(2), x[4], x[5]);
      }, n, other == kGround ? 1 : 2, rest == 0.0);
    }
  }
}

TEST(NumberTangent, LinearDamper) {
  const Eigen::VectorXd n = (Eigen::VectorXd(5) << 0.2, -0.1, -0.3, 0.05, 3.0).finished();
  for (int other : {1, kGround}) {
    CheckForce([other](const Eigen::VectorXd& x) {
      return std::make_unique<LinearDamper>("damper", 0, x.segment<2>(0), other, x.segment<2>(2),
                                            x[4]);
    }, n, other == kGround ? 1 : 2);
  }
}

TEST(NumberTangent, TorsionalSpringDamper) {
  const Eigen::VectorXd n = (Eigen::VectorXd(3) << 20.0, 0.3, 1.5).finished();
  for (int other : {1, kGround}) {
    CheckForce([other](const Eigen::VectorXd& x) {
      return std::make_unique<TorsionalSpringDamper>("spring", 0, other, x[0], x[1], x[2]);
    }, n, other == kGround ? 1 : 2);
  }
}

}  // namespace
}  // namespace dae
