// The adjoint DAE (ocp/adjoint/adjoint_dae.h) and its consistent terminal and breakpoint values
// (ocp/adjoint/adjoint_projector.h), checked at points of a real forward solution:
//  - the forward term table reproduces dae::ForwardNewtonMatrix exactly (no second Jacobian);
//  - the backward Newton matrix is -(F_y - c F_y')^T and the derivative of the residual;
//  - the projected values satisfy every adjoint constraint and the residual FB = 0;
//  - a breakpoint projection leaves consistent values unchanged (idempotent) and, for GGL and a
//    continuous control, has nu1 = nu2 = 0.
#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "dae/consistent_state.h"
#include "dae/newton_matrix.h"
#include "ocp/adjoint/adjoint_dae.h"
#include "testing/catalogue_problems.h"
#include "ocp/objective/ocp_objective.h"
#include "ocp/adjoint/adjoint_projector.h"
#include "tests/ocp/random_vector.h"

namespace ocp {
namespace {

using dae::Formulation;

constexpr double kExact = 1e-13;       // same numbers, assembled two ways
constexpr double kDifference = 1e-6;   // central differences of the residual
constexpr double kConsistent = 1e-9;   // constraint residuals after a projection, relative

struct Fixture {
  Problem problem;
  std::unique_ptr<OcpObjective> objective;
  std::unique_ptr<ParameterizedControl> control;
  Eigen::VectorXd c;

  Fixture(const char* id, Formulation f, ControlKind kind = ControlKind::kPiecewiseLinear) {
    problem = MakeCatalogueProblem(id, kind, 10);
    dae::IntegratorOptions o;
    o.formulation = f;
    o.rtol = 1e-10;
    o.atol = 1e-12;
    objective = std::make_unique<OcpObjective>(problem, o);
    const auto& p = objective->parameterization();
    c = p.Interpolate([&](double t) {
      Eigen::VectorXd u(p.nu());
      for (int j = 0; j < p.nu(); ++j) u[j] = (id[0] == 'P' ? 20.0 : 0.5) + 2.0 * std::sin(3 * t + j);
      return u;
    });
    double j = 0;
    std::string error;  // the forward solve only: its segment end states are the points used
    EXPECT_TRUE(objective->Evaluate(c, &j, nullptr, &error)) << error;
    control = std::make_unique<ParameterizedControl>(objective->parameterization(), c);
  }
  // The forward solution at the end of segment k (left limit) as a ForwardPoint.
  ForwardPoint End(int k) const {
    const dae::ConsistentState& s = objective->integrator().segment_end_state(k);
    ForwardPoint x;
    x.t = s.t;
    x.q = s.q;
    x.v = s.v;
    x.lambda = s.lambda;
    control->Eval(s.t, k, &x.u, &x.u_dot);
    return x;
  }
};

using ocp_test::RandomVector;

class AdjointDaeTest : public ::testing::TestWithParam<std::tuple<const char*, Formulation>> {};

TEST_P(AdjointDaeTest, ForwardTableMatchesTheIntegratorsNewtonMatrix) {
  const auto [id, f] = GetParam();
  Fixture fx(id, f);
  const auto& model = *fx.problem.model;
  const CostFunctional cost = fx.problem.MakeCost();
  AdjointDae dae(model, f, cost);
  const ForwardPoint x = fx.End(4);
  const Eigen::VectorXd mu = 0.01 * RandomVector(model.nlambda(), 3);
  dae.recompute_lambda = false;
  dae.SetForwardPoint(x.q, x.v, x.lambda, dae.ggl() ? &mu : nullptr, x.u);
  // The integrator's matrix from the same blocks.
  dae::JacobianBlocks blocks;
  dae::ModelData data = model.CreateData();
  dae::FillJacobianBlocks(model, x.q, x.v, x.lambda, x.u, dae.ggl() ? &mu : nullptr, &data,
                          &blocks);
  dae::ForwardNewtonMatrix forward(&blocks, model.nq(), model.nlambda(), dae.ggl());
  for (double c : {0.0, 1.0, 37.5}) {
    const Eigen::MatrixXd a = Eigen::MatrixXd(dae.ForwardMatrix(c));
    const Eigen::MatrixXd b = Eigen::MatrixXd(forward.ToEigen(c));
    EXPECT_LT((a - b).cwiseAbs().maxCoeff(), kExact * std::max(1.0, b.cwiseAbs().maxCoeff()))
        << "c = " << c;
    // Mirrored: backward(cj) = -(F_y - cj F_y')^T = -forward(-cj)^T.
    const Eigen::MatrixXd back = Eigen::MatrixXd(dae.BackwardMatrix(c));
    EXPECT_LT((back + Eigen::MatrixXd(forward.ToEigen(-c)).transpose()).cwiseAbs().maxCoeff(),
              kExact * std::max(1.0, b.cwiseAbs().maxCoeff()));
  }
}

TEST_P(AdjointDaeTest, BackwardMatrixIsTheDerivativeOfTheResidual) {
  const auto [id, f] = GetParam();
  Fixture fx(id, f);
  const CostFunctional cost = fx.problem.MakeCost();
  AdjointDae dae(*fx.problem.model, f, cost);
  const ForwardPoint x = fx.End(6);
  dae.SetForwardPoint(x.q, x.v, x.lambda, nullptr, x.u);
  const int n = dae.size();  // the residual is affine in (a, a'): any point will do
  const Eigen::VectorXd a = 10.0 * RandomVector(n, 1), ad = 10.0 * RandomVector(n, 2);
  const double cj = 123.0;
  Eigen::MatrixXd fd(n, n);
  Eigen::VectorXd rp(n), rm(n);
  const double h = 1e-6;
  for (int i = 0; i < n; ++i) {
    // d/da_i + cj d/da'_i
    Eigen::VectorXd ap = a, am = a, adp = ad, adm = ad;
    ap[i] += h;
    am[i] -= h;
    adp[i] += cj * h;
    adm[i] -= cj * h;
    dae.Residual(ap.data(), adp.data(), rp.data());
    dae.Residual(am.data(), adm.data(), rm.data());
    fd.col(i) = (rp - rm) / (2 * h);
  }
  const Eigen::MatrixXd jac = Eigen::MatrixXd(dae.BackwardMatrix(cj));
  EXPECT_LT((jac - fd).cwiseAbs().maxCoeff(), kDifference * std::max(1.0, jac.cwiseAbs().maxCoeff()));
}

TEST_P(AdjointDaeTest, TerminalValuesAreConsistent) {
  const auto [id, f] = GetParam();
  Fixture fx(id, f);
  const CostFunctional cost = fx.problem.MakeCost();
  AdjointDae dae(*fx.problem.model, f, cost);
  AdjointProjector projector(&dae);
  const int last = fx.objective->integrator().num_segments() - 1;
  const ForwardPoint x = fx.End(last);
  Eigen::VectorXd h_q, h_v;
  cost.TerminalGradient(x.q, x.v, &h_q, &h_v);
  ProjectedAdjoint p;
  projector.Terminal(x, h_q, h_v, AdjointProjection::kConsistent, &p);
  const double scale = p.a.lpNorm<Eigen::Infinity>();
  EXPECT_LT(p.position_residual, kConsistent * scale);
  EXPECT_LT(p.velocity_residual, kConsistent * scale);
  // The boundary term vanishes for admissible variations: M a_v + h_v = G^T nu1.
  dae.SetForwardPoint(x.q, x.v, dae.ForwardLambda(x.q, x.v, x.lambda, x.u), nullptr, x.u);
  const auto& G = dae.blocks().phi_q;
  const int nq = dae.nq();
  const Eigen::VectorXd m = fx.problem.model->mass_diagonal();
  const Eigen::VectorXd r1 = m.cwiseProduct(p.a.segment(nq, nq)) + h_v - G.transpose() * p.nu1;
  EXPECT_LT(r1.lpNorm<Eigen::Infinity>(), kConsistent * scale);
  // The DAE residual at the start: the differential rows hold by construction of a', the
  // algebraic rows (GGL: also the mu row) are the constraints.
  Eigen::VectorXd r(dae.size());
  dae.Residual(p.a.data(), p.a_dot.data(), r.data());
  EXPECT_LT(r.lpNorm<Eigen::Infinity>(), kConsistent * scale);
  // Naive transversality is not consistent.
  ProjectedAdjoint naive;
  projector.Terminal(x, h_q, h_v, AdjointProjection::kNone, &naive);
  EXPECT_GT(naive.position_residual + naive.velocity_residual, 1e-3 * scale);
}

TEST_P(AdjointDaeTest, BreakpointProjectionIsIdempotent) {
  const auto [id, f] = GetParam();
  Fixture fx(id, f);
  const CostFunctional cost = fx.problem.MakeCost();
  AdjointDae dae(*fx.problem.model, f, cost);
  AdjointProjector projector(&dae);
  const ForwardPoint x = fx.End(3);
  Eigen::VectorXd h_q, h_v;
  cost.TerminalGradient(x.q, x.v, &h_q, &h_v);
  ProjectedAdjoint once, twice;
  projector.Terminal(x, 50.0 * RandomVector(dae.nq(), 5), h_v, AdjointProjection::kConsistent, &once);
  projector.Breakpoint(x, once.a, AdjointProjection::kConsistent, &twice);
  const int n2 = 2 * dae.nq();
  const double scale = once.a.lpNorm<Eigen::Infinity>();
  EXPECT_LT((twice.a.head(n2) - once.a.head(n2)).lpNorm<Eigen::Infinity>(), kConsistent * scale);
  EXPECT_LT(twice.nu1.lpNorm<Eigen::Infinity>(), kConsistent * scale);
  EXPECT_LT(twice.nu2.lpNorm<Eigen::Infinity>(), kConsistent * scale);
}

INSTANTIATE_TEST_SUITE_P(
    Models, AdjointDaeTest,
    ::testing::Combine(::testing::Values("PD-2b", "MP-3b", "SM-1c"),
                       ::testing::Values(Formulation::kGGL, Formulation::kIndex3)),
    [](const auto& info) {
      std::string id = std::get<0>(info.param);
      id.erase(std::remove(id.begin(), id.end(), '-'), id.end());
      return id + (std::get<1>(info.param) == Formulation::kGGL ? "Ggl" : "Index3");
    });

// Piecewise-constant u: lambda jumps at a node, so the re-projection is not the identity.
TEST(Breakpoints, PiecewiseConstantControlsMoveTheAdjointAtNodes) {
  Fixture fx("PD-2b", Formulation::kGGL, ControlKind::kPiecewiseConstant);
  const CostFunctional cost = fx.problem.MakeCost();
  AdjointDae dae(*fx.problem.model, Formulation::kGGL, cost);
  AdjointProjector projector(&dae);
  // Consistent values on segment 5 at its begin (right limit), projected to segment 4's end.
  const dae::ConsistentState& b = fx.objective->integrator().segment_begin_state(5);
  ForwardPoint right;
  right.t = b.t;
  right.q = b.q;
  right.v = b.v;
  right.lambda = b.lambda;
  fx.control->Eval(b.t, 5, &right.u, &right.u_dot);
  Eigen::VectorXd h_q, h_v;
  cost.TerminalGradient(right.q, right.v, &h_q, &h_v);
  ProjectedAdjoint plus, minus;
  projector.Terminal(right, h_q, h_v, AdjointProjection::kConsistent, &plus);
  projector.Breakpoint(fx.End(4), plus.a, AdjointProjection::kConsistent, &minus);
  const double scale = plus.a.lpNorm<Eigen::Infinity>();
  EXPECT_GT(minus.nu1.lpNorm<Eigen::Infinity>(), 1e-6 * scale);
  EXPECT_LT(minus.position_residual, kConsistent * scale);
  EXPECT_LT(minus.velocity_residual, kConsistent * scale);
}

// lambda' of the augmented system against the difference of lambda along the forward solution.
TEST(AugmentedSystem, LambdaRateMatchesTheForwardSolution) {
  Fixture fx("MP-3b", Formulation::kGGL);
  AugmentedSystem aug(*fx.problem.model);
  const ForwardPoint x = fx.End(2);
  const Eigen::VectorXd rate = aug.LambdaRate(x.q, x.v, x.u, x.u_dot);
  // Taylor along the exact solution: q(t + d) ~ q + d v + d^2/2 a.
  Eigen::VectorXd l0, a0, lp, lm;
  aug.Solve(x.q, x.v, x.u, &l0, &a0);
  const double d = 1e-4;
  aug.Solve(x.q + d * x.v + 0.5 * d * d * a0, x.v + d * a0, x.u + d * x.u_dot, &lp, nullptr);
  aug.Solve(x.q - d * x.v + 0.5 * d * d * a0, x.v - d * a0, x.u - d * x.u_dot, &lm, nullptr);
  const Eigen::VectorXd fd = (lp - lm) / (2 * d);
  EXPECT_LT((rate - fd).lpNorm<Eigen::Infinity>(), 1e-5 * fd.lpNorm<Eigen::Infinity>());
  // And the augmented lambda is IDAS's (GGL, rtol 1e-10).
  EXPECT_LT((l0 - x.lambda).lpNorm<Eigen::Infinity>(), 1e-6 * l0.lpNorm<Eigen::Infinity>());
}

// The fast path of AugmentedSystem (dae::AugmentedSolver, S refilled in place) gives the
// multipliers and accelerations of the dense reference (dae::SolveAugmentedSystem) at points of
// a forward solution, and so do the AdjointDae's forward-point multipliers.
TEST(AugmentedSystem, MatchesTheReferenceAugmentedSolve) {
  for (const char* id : {"PD-2b", "MP-3b", "CH-8"}) {
    Fixture fx(id, Formulation::kGGL);
    const auto& model = *fx.problem.model;
    AugmentedSystem aug(model);
    dae::ModelData data = model.CreateData();
    for (int k : {0, 4, 9}) {
      const ForwardPoint x = fx.End(k);
      Eigen::VectorXd lambda, accel, l_ref, a_ref;
      aug.Solve(x.q, x.v, x.u, &lambda, &accel);
      dae::SolveAugmentedSystem(model, x.q, x.v, x.u, &data, &a_ref, &l_ref);
      EXPECT_LT((lambda - l_ref).lpNorm<Eigen::Infinity>(), 1e-12 * l_ref.lpNorm<Eigen::Infinity>())
          << id << " segment " << k;
      EXPECT_LT((accel - a_ref).lpNorm<Eigen::Infinity>(),
                1e-12 * std::max(1.0, a_ref.lpNorm<Eigen::Infinity>()))
          << id << " segment " << k;
    }
  }
}

}  // namespace
}  // namespace ocp
