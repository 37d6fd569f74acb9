// The catalogue's design problems solved from their start designs with both minimisers
// (docs/mechanism-design.md quotes these runs): DS-1's maximum deviation below the literature's
// 0.0019 with every constraint and bound holding; DS-5's shaking force reduced with both RMS
// bearing-force limits holding, both minimisers at the same optimum.
#include <cmath>

#include <gtest/gtest.h>

#include "design/catalogue.h"
#include "optim/constrained_minimizer.h"
#include "design/design_nlp.h"

namespace design {
namespace {

optim::MinimizerSummary Solve(const DesignProblem& p, optim::MinimizerMethod method) {
  MechanismDesignNlp nlp(p);
  optim::MinimizerOptions o;
  o.method = method;
  o.max_iterations = 3000;
  o.scale = p.scale;
  return optim::Minimize(&nlp, o);
}

std::vector<optim::MinimizerMethod> Methods() {
  std::vector<optim::MinimizerMethod> m{optim::MinimizerMethod::kGradientProjection};
  if (optim::HaveIpopt()) m.push_back(optim::MinimizerMethod::kIpopt);
  return m;
}

TEST(CatalogueResultsTest, Ds1DeviationBelowTheLiterature) {
  const DesignProblem p = Ds1Problem();
  for (optim::MinimizerMethod method : Methods()) {
    const optim::MinimizerSummary s = Solve(p, method);
    ASSERT_TRUE(s.converged) << s.method << ": " << s.stop_reason;
    EXPECT_LE(s.max_violation, 1e-8) << s.method;
    // The deviation itself from a fresh analysis of the final design (not the bound variable).
    const DesignEvaluation e(p.mechanism, p.grid, s.b, p.analysis);
    const Eigen::VectorXd above = e.PointValues(p.constraints[0].functional).array() + s.b[8];
    const double deviation = above.cwiseAbs().maxCoeff();
    EXPECT_LE(deviation, 0.0019) << s.method;
    EXPECT_NEAR(deviation, s.cost, 1e-8) << s.method;
    for (int k = 0; k < 9; ++k) {
      EXPECT_GE(s.b[k], p.lower[k] - 1e-12) << s.method << " b" << k + 1;
      EXPECT_LE(s.b[k], p.upper[k] + 1e-12) << s.method << " b" << k + 1;
    }
    EXPECT_GE(4.0 - e.Value(p.constraints[2].functional), 4.0 - 1e-8) << s.method;
    for (int c = 3; c < 6; ++c) EXPECT_LE(e.Value(p.constraints[c].functional), 1e-8) << s.method;
  }
}

TEST(CatalogueResultsTest, Ds5BalancedWithinTheBearingLimits) {
  const DesignProblem p = Ds5Problem();
  const Ds5Forces unbalanced = Ds5RmsForces(Eigen::Vector3d::Zero());
  std::vector<double> ratios;
  for (optim::MinimizerMethod method : Methods()) {
    const optim::MinimizerSummary s = Solve(p, method);
    ASSERT_TRUE(s.converged) << s.method << ": " << s.stop_reason;
    const Ds5Forces f = Ds5RmsForces(s.b);
    EXPECT_LE(f.f1, 1.25 * unbalanced.f1 * (1 + 1e-8)) << s.method;
    EXPECT_LE(f.f4, 1.25 * unbalanced.f4 * (1 + 1e-8)) << s.method;
    EXPECT_NEAR(f.shaking, s.cost, 1e-12) << s.method;
    ratios.push_back(f.shaking / unbalanced.shaking);
    EXPECT_LT(ratios.back(), 0.69) << s.method;  // better than the earlier literature's design
  }
  if (ratios.size() == 2) {
    EXPECT_NEAR(ratios[0], ratios[1], 1e-6);
  }
}

}  // namespace
}  // namespace design
