// Both constrained minimisers on problems with known solutions: a disc constraint (multiplier
// sqrt(5) - 1), an equality (multiplier -1) and a discrete Chebyshev fit with two parametric
// groups (best line to x^2 on [0, 1]: error 1/8, the seed's min-max form).
#include <cmath>
#include <functional>

#include <gtest/gtest.h>

#include "optim/constrained_minimizer.h"

namespace optim {
namespace {

// A ConstrainedProblem from closures (values and dense gradients).
class ClosureProblem : public ConstrainedProblem {
 public:
  std::function<double(const Eigen::VectorXd&)> f;
  std::function<Eigen::VectorXd(const Eigen::VectorXd&)> grad_f;
  std::function<Eigen::VectorXd(const Eigen::VectorXd&)> c;
  std::function<Eigen::MatrixXd(const Eigen::VectorXd&)> jac_c;
  std::vector<ConstraintInfo> info;
  Eigen::VectorXd x0, lo, up;

  int num_variables() const override { return static_cast<int>(x0.size()); }
  const std::vector<ConstraintInfo>& constraints() const override { return info; }
  Eigen::VectorXd start() const override { return x0; }
  Eigen::VectorXd lower() const override { return lo; }
  Eigen::VectorXd upper() const override { return up; }
  std::vector<std::string> variable_names() const override {
    std::vector<std::string> n;
    for (int k = 0; k < x0.size(); ++k) n.push_back("x" + std::to_string(k));
    return n;
  }
  bool Evaluate(const Eigen::VectorXd& b, double* cost, Eigen::VectorXd* values,
                std::string*) override {
    ++analyses_;
    last_ = b;
    *cost = f(b);
    *values = c(b);
    return true;
  }
  void Gradients(const std::vector<int>& which, Eigen::VectorXd* g, Eigen::MatrixXd* j) override {
    *g = grad_f(last_);
    const Eigen::MatrixXd all = jac_c(last_);
    j->resize(which.size(), last_.size());
    for (size_t i = 0; i < which.size(); ++i) j->row(i) = all.row(which[i]);
    adjoints_ += static_cast<int>(which.size());
  }
  int analyses() const override { return analyses_; }
  int adjoint_solves() const override { return adjoints_; }

 private:
  Eigen::VectorXd last_;
  int analyses_ = 0, adjoints_ = 0;
};

constexpr double kInf = std::numeric_limits<double>::infinity();

ClosureProblem Disc() {
  ClosureProblem p;
  p.f = [](const Eigen::VectorXd& x) { return (x - Eigen::Vector2d(2, 1)).squaredNorm(); };
  p.grad_f = [](const Eigen::VectorXd& x) {
    return Eigen::VectorXd(2 * (x - Eigen::Vector2d(2, 1)));
  };
  p.c = [](const Eigen::VectorXd& x) { return Eigen::VectorXd::Constant(1, x.squaredNorm() - 1); };
  p.jac_c = [](const Eigen::VectorXd& x) { return Eigen::MatrixXd(2 * x.transpose()); };
  p.info = {{"disc"}};
  p.x0 = Eigen::Vector2d(0.1, -0.2);
  p.lo = Eigen::Vector2d::Constant(-kInf);
  p.up = Eigen::Vector2d::Constant(kInf);
  return p;
}

ClosureProblem Chebyshev(int points) {
  // x = (p0, p1, t): minimise t s.t. +-(s_j^2 - p0 - p1 s_j) - t <= 0.
  ClosureProblem p;
  Eigen::VectorXd s = Eigen::VectorXd::LinSpaced(points, 0.0, 1.0);
  p.f = [](const Eigen::VectorXd& x) { return x[2]; };
  p.grad_f = [](const Eigen::VectorXd&) { return Eigen::Vector3d(0, 0, 1).eval(); };
  p.c = [s, points](const Eigen::VectorXd& x) {
    Eigen::VectorXd c(2 * points);
    for (int j = 0; j < points; ++j) {
      const double e = s[j] * s[j] - x[0] - x[1] * s[j];
      c[j] = e - x[2];
      c[points + j] = -e - x[2];
    }
    return c;
  };
  p.jac_c = [s, points](const Eigen::VectorXd&) {
    Eigen::MatrixXd j(2 * points, 3);
    for (int k = 0; k < points; ++k) {
      j.row(k) << -1, -s[k], -1;
      j.row(points + k) << 1, s[k], -1;
    }
    return j;
  };
  for (int g = 0; g < 2; ++g)
    for (int j = 0; j < points; ++j) p.info.push_back({"e" + std::to_string(g), false, g, j});
  p.x0 = Eigen::Vector3d(0.3, 0.2, 0.9);
  p.lo = Eigen::Vector3d::Constant(-kInf);
  p.up = Eigen::Vector3d::Constant(kInf);
  return p;
}

std::vector<MinimizerMethod> Methods() {
  std::vector<MinimizerMethod> m{MinimizerMethod::kGradientProjection};
  if (HaveIpopt()) m.push_back(MinimizerMethod::kIpopt);
  return m;
}

TEST(MinimizerTest, DiscConstraintAndItsMultiplier) {
  for (MinimizerMethod method : Methods()) {
    ClosureProblem p = Disc();
    MinimizerOptions o;
    o.method = method;
    const MinimizerSummary s = Minimize(&p, o);
    ASSERT_TRUE(s.converged) << s.method << ": " << s.stop_reason;
    EXPECT_NEAR(s.b[0], 2 / std::sqrt(5.0), 1e-6) << s.method;
    EXPECT_NEAR(s.b[1], 1 / std::sqrt(5.0), 1e-6) << s.method;
    EXPECT_NEAR(s.multipliers[0], std::sqrt(5.0) - 1, 1e-5) << s.method;
    ASSERT_EQ(s.active.size(), 1u) << s.method;
    EXPECT_EQ(s.active[0].name, "disc");
    EXPECT_GT(s.iterations, 0);
    EXPECT_EQ(s.analyses, p.analyses());
  }
}

TEST(MinimizerTest, EqualityAndBound) {
  for (MinimizerMethod method : Methods()) {
    ClosureProblem p;
    // minimise x0^2 + x1^2 subject to x0 + x1 = 1 and x1 <= 0.2: (0.8, 0.2), mu_eq = -1.6,
    // bound multiplier 1.2.
    p.f = [](const Eigen::VectorXd& x) { return x.squaredNorm(); };
    p.grad_f = [](const Eigen::VectorXd& x) { return Eigen::VectorXd(2 * x); };
    p.c = [](const Eigen::VectorXd& x) { return Eigen::VectorXd::Constant(1, x.sum() - 1); };
    p.jac_c = [](const Eigen::VectorXd&) { return Eigen::MatrixXd::Ones(1, 2).eval(); };
    p.info = {{"sum", true}};
    p.x0 = Eigen::Vector2d(0.0, 0.0);
    p.lo = Eigen::Vector2d::Constant(-kInf);
    p.up = Eigen::Vector2d(kInf, 0.2);
    MinimizerOptions o;
    o.method = method;
    const MinimizerSummary s = Minimize(&p, o);
    ASSERT_TRUE(s.converged) << s.method << ": " << s.stop_reason;
    EXPECT_NEAR(s.b[0], 0.8, 1e-6) << s.method;
    EXPECT_NEAR(s.b[1], 0.2, 1e-6) << s.method;
    EXPECT_NEAR(s.multipliers[0], -1.6, 1e-5) << s.method;
    bool bound_found = false;
    for (const auto& a : s.active)
      if (a.name == "upper bound x1") {
        bound_found = true;
        EXPECT_NEAR(a.multiplier, 1.2, 1e-5) << s.method;
      }
    EXPECT_TRUE(bound_found) << s.method;
  }
}

TEST(MinimizerTest, ChebyshevFitThroughParametricGroups) {
  for (MinimizerMethod method : Methods()) {
    ClosureProblem p = Chebyshev(21);
    MinimizerOptions o;
    o.method = method;
    const MinimizerSummary s = Minimize(&p, o);
    ASSERT_TRUE(s.converged) << s.method << ": " << s.stop_reason;
    EXPECT_NEAR(s.cost, 0.125, 1e-7) << s.method;
    EXPECT_NEAR(s.b[1], 1.0, 1e-6) << s.method;
    EXPECT_NEAR(s.b[0], -0.125, 1e-6) << s.method;
    // Three alternation points: 0 and 1 above the line... with multipliers 1/4, 1/2, 1/4.
    EXPECT_NEAR(s.multipliers.sum(), 1.0, 1e-6) << s.method;
  }
}

TEST(MinimizerTest, ActiveSetCountsOnlyRelativeMaxima) {
  ClosureProblem p = Chebyshev(201);
  MinimizerOptions o;
  o.active_fraction = 0.5;  // half the grid is epsilon-active near the optimum
  const MinimizerSummary s = MinimizeGradientProjection(&p, o);
  ASSERT_TRUE(s.converged) << s.stop_reason;
  EXPECT_NEAR(s.cost, 0.125, 1e-7);
  EXPECT_LE(s.active.size(), 4u);
  // Adjoint (gradient) work: a few rows per iteration, not 402.
  EXPECT_LT(s.adjoint_solves, 10 * (s.iterations + 1));
}

}  // namespace
}  // namespace optim
