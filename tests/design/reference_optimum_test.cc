// DS-5's optimum from the independent minimal-coordinate reference (problems/reference/four_bar.h):
// the same design problem posed on the reference's forces (periodic trapezoid on the same 72
// points, central-difference gradients) and solved by IPOPT, a standard NLP method, gives the
// shaking-force ratio r of the design layer's adjoint-based solve to 1e-4.
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "design/catalogue.h"
#include "optim/constrained_minimizer.h"
#include "design/design_nlp.h"
#include "problems/reference/four_bar.h"

namespace design {
namespace {

struct RmsForces {
  double f1 = 0, f4 = 0, shaking = 0;
};

RmsForces ReferenceRms(const Eigen::Vector3d& b, int points) {
  const problems::FourBar m = problems::Ds5FourBar(b);
  RmsForces r;
  for (int j = 0; j < points; ++j) {
    const problems::FourBarState s = SolveFourBar(m, 2 * M_PI * j / points, kDs5Omega, 0.0);
    r.f1 += s.f_o2.squaredNorm() / points;
    r.f4 += s.f_o4.squaredNorm() / points;
    r.shaking += (s.f_o2 + s.f_o4).squaredNorm() / points;
  }
  return {std::sqrt(r.f1), std::sqrt(r.f4), std::sqrt(r.shaking)};
}

// DS-5 on the reference, gradients by central differences.
class ReferenceDs5 : public optim::ConstrainedProblem {
 public:
  ReferenceDs5() : unbalanced_(ReferenceRms(Eigen::Vector3d::Zero(), 72)) {}
  int num_variables() const override { return 3; }
  const std::vector<optim::ConstraintInfo>& constraints() const override { return info_; }
  Eigen::VectorXd start() const override { return Eigen::Vector3d(0.3, 0, 0); }
  Eigen::VectorXd lower() const override { return Eigen::Vector3d(0, -0.1, -0.1); }
  Eigen::VectorXd upper() const override { return Eigen::Vector3d(2, 0.1, 0.1); }
  std::vector<std::string> variable_names() const override { return {"b1", "b2", "b3"}; }
  bool Evaluate(const Eigen::VectorXd& b, double* cost, Eigen::VectorXd* values,
                std::string*) override {
    ++analyses_;
    last_ = b;
    Eigen::Vector3d all = Values(b);
    *cost = all[0];
    *values = all.tail(2);
    return true;
  }
  void Gradients(const std::vector<int>& which, Eigen::VectorXd* g, Eigen::MatrixXd* jac) override {
    Eigen::Matrix3d d;  // rows: cost, c1, c2; columns: variables
    for (int k = 0; k < 3; ++k) {
      const double h = k == 0 ? 1e-6 : 1e-8;
      Eigen::VectorXd bp = last_, bm = last_;
      bp[k] += h;
      bm[k] -= h;
      d.col(k) = (Values(bp) - Values(bm)) / (2 * h);
    }
    *g = d.row(0).transpose();
    jac->resize(which.size(), 3);
    for (size_t i = 0; i < which.size(); ++i) jac->row(i) = d.row(1 + which[i]);
  }
  int analyses() const override { return analyses_; }
  int adjoint_solves() const override { return 0; }
  double unbalanced_shaking() const { return unbalanced_.shaking; }

 private:
  Eigen::Vector3d Values(const Eigen::VectorXd& b) const {
    const RmsForces f = ReferenceRms(b, 72);
    return {f.shaking, f.f1 - 1.25 * unbalanced_.f1, f.f4 - 1.25 * unbalanced_.f4};
  }
  RmsForces unbalanced_;
  std::vector<optim::ConstraintInfo> info_{{"bearing1_rms"}, {"bearing4_rms"}};
  Eigen::VectorXd last_;
  int analyses_ = 0;
};

TEST(ReferenceOptimumTest, Ds5RatioMatchesTheReferenceOptimum) {
  if (!optim::HaveIpopt()) GTEST_SKIP() << "built without IPOPT";
  ReferenceDs5 reference;
  optim::MinimizerOptions o;
  o.method = optim::MinimizerMethod::kIpopt;
  const optim::MinimizerSummary ref = optim::Minimize(&reference, o);
  ASSERT_TRUE(ref.converged) << ref.stop_reason;
  const double r_reference = ref.cost / reference.unbalanced_shaking();

  const DesignProblem p = Ds5Problem(72);
  MechanismDesignNlp nlp(p);
  optim::MinimizerOptions gp;
  gp.scale = p.scale;
  const optim::MinimizerSummary s = optim::Minimize(&nlp, gp);
  ASSERT_TRUE(s.converged) << s.stop_reason;
  const double r = s.cost / Ds5RmsForces(Eigen::Vector3d::Zero()).shaking;
  EXPECT_NEAR(r, r_reference, 1e-4);
  EXPECT_NEAR(s.b[0], ref.b[0], 1e-4);
}

}  // namespace
}  // namespace design
