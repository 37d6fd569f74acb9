// Adjoint design sensitivities (design/design_evaluation.h) against central differences of the
// analyses, for every functional of DS-1 and DS-5 at three designs each, and a Taylor test:
// |psi(b + e d) - psi(b) - e grad.d| falls as e^2.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "design/catalogue.h"
#include "design/design_evaluation.h"

namespace design {
namespace {

// Every scalar of a problem: the cost, each grid point of a grid-point constraint, each other
// constraint, as (functional, grid index or -1).
struct Scalar {
  const Functional* f;
  int j;
};

std::vector<Scalar> Scalars(const DesignProblem& p) {
  std::vector<Scalar> s{{&p.cost, -1}};
  for (const auto& c : p.constraints) {
    if (c.functional.kind() == FunctionalKind::kGridPoint) {
      for (int j = 0; j < static_cast<int>(p.grid.alphas.size()); ++j) s.push_back({&c.functional, j});
    } else {
      s.push_back({&c.functional, -1});
    }
  }
  return s;
}

double ValueAt(const DesignProblem& p, const Eigen::VectorXd& b, const Scalar& s,
               const Eigen::VectorXd& q_start) {
  const DesignEvaluation e(p.mechanism, p.grid, b, p.analysis, q_start);
  return s.j < 0 ? e.Value(*s.f) : e.PointValues(*s.f)[s.j];
}

void CheckAgainstDifferences(const DesignProblem& p, const Eigen::VectorXd& b, double tolerance) {
  DesignEvaluation e(p.mechanism, p.grid, b, p.analysis);
  const Eigen::VectorXd q0 = e.analysis().points[0].q;
  for (const Scalar& s : Scalars(p)) {
    const Eigen::VectorXd grad = s.j < 0 ? e.Gradient(*s.f) : e.PointGradient(*s.f, s.j);
    for (int k = 0; k < b.size(); ++k) {
      const double h = 1e-5 * std::max(1.0, std::abs(b[k]));
      Eigen::VectorXd bp = b, bm = b;
      bp[k] += h;
      bm[k] -= h;
      const double fd = (ValueAt(p, bp, s, q0) - ValueAt(p, bm, s, q0)) / (2 * h);
      const double scale = std::max({1e-3, grad.cwiseAbs().maxCoeff(), std::abs(fd)});
      EXPECT_NEAR(grad[k], fd, tolerance * scale)
          << p.id << " " << s.f->name() << " j=" << s.j << " b" << k + 1;
    }
  }
}

TEST(SensitivityTest, Ds1MatchesCentralDifferences) {
  const DesignProblem p = Ds1Problem();
  Eigen::VectorXd b2(9), b3(9);
  b2 << 3.3, 11.5, 12.6, 0.05, -0.1, -15.9, 5.6, 0.35, 0.4;
  b3 << 2.5, 12.8, 11.2, -0.04, 0.12, -16.5, 4.2, 0.7, 0.2;
  for (const Eigen::VectorXd& b : {p.start, b2, b3}) CheckAgainstDifferences(p, b, 1e-6);
}

TEST(SensitivityTest, Ds5MatchesCentralDifferences) {
  const DesignProblem p = Ds5Problem(36);
  for (const Eigen::Vector3d& b : {Eigen::Vector3d(p.start), Eigen::Vector3d(0.2, 0.04, 0.01),
                                   Eigen::Vector3d(0.8, -0.03, 0.05)})
    CheckAgainstDifferences(p, b, 1e-6);
}

// Taylor remainder of every scalar along a fixed direction: the ratio of successive remainders
// for e -> e/10 is ~100 over three decades.
void CheckTaylor(const DesignProblem& p, const Eigen::VectorXd& b, const Eigen::VectorXd& d) {
  DesignEvaluation e(p.mechanism, p.grid, b, p.analysis);
  const Eigen::VectorXd q0 = e.analysis().points[0].q;
  for (const Scalar& s : Scalars(p)) {
    if (s.f->kind() == FunctionalKind::kDesign) continue;  // linear in b: no remainder
    const double f0 = ValueAt(p, b, s, q0);
    const double slope = (s.j < 0 ? e.Gradient(*s.f) : e.PointGradient(*s.f, s.j)).dot(d);
    std::vector<double> remainders;
    for (double eps : {1e-1, 1e-2, 1e-3, 1e-4})
      remainders.push_back(std::abs(ValueAt(p, b + eps * d, s, q0) - f0 - eps * slope));
    for (size_t i = 0; i + 1 < remainders.size(); ++i) {
      const double ratio = remainders[i] / remainders[i + 1];
      EXPECT_GT(ratio, 60.0) << p.id << " " << s.f->name() << " j=" << s.j << " step " << i;
      EXPECT_LT(ratio, 160.0) << p.id << " " << s.f->name() << " j=" << s.j << " step " << i;
    }
  }
}

TEST(SensitivityTest, Ds1TaylorRemainderIsQuadratic) {
  const DesignProblem p = Ds1Problem();
  Eigen::VectorXd d(9);
  d << 0.3, -0.2, 0.25, 0.02, 0.03, 0.2, 0.3, 0.05, 0.0;
  CheckTaylor(p, p.start, d);
}

TEST(SensitivityTest, Ds5TaylorRemainderIsQuadratic) {
  const DesignProblem p = Ds5Problem(36);
  CheckTaylor(p, Eigen::Vector3d(0.2, 0.04, 0.01), Eigen::Vector3d(0.1, 0.02, -0.015));
}

}  // namespace
}  // namespace design
