// The minimal-coordinate reference solver: closed-form LQ solution (SM-1c), derivative checks of
// the Pontryagin system, the catalogue values of docs/catalogue.md §6, zero-cost problems, and the
// independence of J from the solver's tolerances and shooting mesh.
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <unsupported/Eigen/MatrixFunctions>

#include "common/input_error.h"
#include "problems/minimal/minimal_model.h"
#include "problems/reference/pontryagin_system.h"
#include "problems/reference/solve_reference.h"

namespace problems {
namespace {

constexpr double kClosedFormTol = 1e-9;  // reference vs the LQ matrix-exponential solution
constexpr double kRefinementTol = 1e-9;  // relative change of J, tolerances and mesh tightened
constexpr double kDerivativeTol = 1e-6;  // analytic (dual) vs central differences, relative
constexpr int kFineGrid = 2000;          // output intervals of the shared solutions

// Each catalogue problem is solved once per test binary (default options, output on a fine
// uniform grid that contains the nodes of twice the default shooting intervals).
const ReferenceSolution& Solved(const std::string& id) {
  static std::map<std::string, ReferenceSolution> cache;
  auto it = cache.find(id);
  if (it == cache.end()) {
    const ReferenceProblem problem = ReferenceProblem::Catalogue(id);
    ReferenceOptions options;
    for (int k = 0; k <= kFineGrid; ++k) options.output_times.push_back(problem.tf * k / kFineGrid);
    it = cache.emplace(id, SolveReference(problem, options)).first;
  }
  return it->second;
}

// ---- SM-1c: the closed-form linear-quadratic solution ----
//
// x = [x, x'], x' = A x + B u, tie force f = c^T x + d u (minimal_sliding_masses.h),
// r = u^2 + f^2 = x^T Q x + 2 x^T S u + R u^2, H = r / 2 + p^T (A x + B u):
//   u = -(S^T x + B^T p) / R,   [x; p]' = Z [x; p],
//   Z = [A - B S^T / R, -B B^T / R; -(Q - S S^T / R), -(A - B S^T / R)^T],
//   p(tf) = 0  =>  p0 = -Phi22^-1 Phi21 x0 with Phi = exp(Z tf).
struct LqSolution {
  Eigen::Matrix4d z;
  Eigen::Vector4d y0;
  Eigen::RowVector4d gain;  // u = gain * [x; p]
  Eigen::Matrix4d weight;   // r = y^T weight y
};

LqSolution SlidingMassesLq(double m1, double k1, double m2, double k2, const Eigen::Vector2d& x0,
                           double tf) {
  const double m = m1 + m2, k = k1 + k2;
  Eigen::Matrix2d a;
  a << 0.0, 1.0, -k / m, 0.0;
  const Eigen::Vector2d b(0.0, 1.0 / m);
  const Eigen::Vector2d c(k1 - m1 * k / m, 0.0);
  const double d = m1 / m - 1.0;
  const Eigen::Matrix2d q = c * c.transpose();
  const Eigen::Vector2d s = c * d;
  const double r = 1.0 + d * d;
  const Eigen::Matrix2d at = a - b * s.transpose() / r;
  LqSolution lq;
  lq.z << at, -b * b.transpose() / r, -(q - s * s.transpose() / r), -at.transpose();
  const Eigen::Matrix4d phi = (lq.z * tf).exp();
  const Eigen::Vector2d p0 = -phi.bottomRightCorner<2, 2>().inverse() * phi.bottomLeftCorner<2, 2>() * x0;
  lq.y0 << x0, p0;
  lq.gain << -s.transpose() / r, -b.transpose() / r;
  // r = [x; u]^T [Q S; S^T R] [x; u] with u = gain y.
  Eigen::Matrix<double, 3, 4> e;
  e << Eigen::Matrix<double, 2, 4>::Identity(), lq.gain;
  Eigen::Matrix3d w;
  w << q, s, s.transpose(), r;
  lq.weight = e.transpose() * w * e;
  return lq;
}

TEST(ReferenceSolver, SlidingMassesMatchClosedFormLq) {
  const ReferenceProblem problem = ReferenceProblem::Catalogue("SM-1c");
  const ReferenceSolution& sol = Solved("SM-1c");
  ASSERT_EQ(sol.status, ReferenceStatus::kConverged) << sol.message;
  const LqSolution lq = SlidingMassesLq(problem.sm.m1, problem.sm.k1, problem.sm.m2, problem.sm.k2,
                                        problem.x0, problem.tf);
  // J = 1/2 int y^T W y dt by Van Loan: exp([-Z^T W; 0 Z] tf) = [., F12; 0, F22],
  // int_0^tf exp(Z^T t) W exp(Z t) dt = F22^T F12.
  Eigen::Matrix<double, 8, 8> vl = Eigen::Matrix<double, 8, 8>::Zero();
  vl.topLeftCorner<4, 4>() = -lq.z.transpose();
  vl.topRightCorner<4, 4>() = lq.weight;
  vl.bottomRightCorner<4, 4>() = lq.z;
  const Eigen::Matrix<double, 8, 8> f = (vl * problem.tf).exp();
  const Eigen::Matrix4d gram = f.bottomRightCorner<4, 4>().transpose() * f.topRightCorner<4, 4>();
  const double j_exact = 0.5 * lq.y0.dot(gram * lq.y0);
  EXPECT_NEAR(sol.J, j_exact, kClosedFormTol * j_exact);
  // The LQ value function: J* = x0^T P(0) x0 / 2 = x0 . p0 / 2.
  EXPECT_NEAR(j_exact, 0.5 * problem.x0.dot(lq.y0.tail<2>()), 1e-12 * j_exact);
  double max_du = 0.0, max_dx = 0.0;
  for (size_t k = 0; k < sol.t.size(); ++k) {
    const Eigen::Vector4d y = (lq.z * sol.t[k]).exp() * lq.y0;
    max_du = std::max(max_du, std::abs(sol.u(0, k) - lq.gain.dot(y)));
    max_dx = std::max(max_dx, (sol.x.col(k) - y.head<2>()).lpNorm<Eigen::Infinity>());
  }
  EXPECT_LT(max_du, kClosedFormTol);
  EXPECT_LT(max_dx, kClosedFormTol);
  std::printf("SM-1c vs closed form: J %.13f exact %.13f (rel %.1e), max |du| %.1e, max |dx| %.1e\n",
              sol.J, j_exact, std::abs(sol.J - j_exact) / j_exact, max_du, max_dx);
}

// ---- the Pontryagin system's derivatives against central differences ----

void CheckDerivatives(const std::string& id) {
  SCOPED_TRACE(id);
  const ReferenceProblem problem = ReferenceProblem::Catalogue(id);
  const auto model = problem.MakeModel();
  const PontryaginCost cost = problem.MakeCost(*model);
  const auto sys = MakePontryaginSystem(*model, cost);
  const int nx = sys->nx(), ny = 2 * nx;
  std::srand(3);
  const Eigen::VectorXd y = Eigen::VectorXd::Random(ny);

  // Jacobian of y' = G(y).
  Eigen::VectorXd g(ny), gp(ny), gm(ny);
  Eigen::MatrixXd jac;
  sys->Jacobian(y.data(), g.data(), &jac);
  sys->Rhs(y.data(), gp.data());
  EXPECT_LT((g - gp).lpNorm<Eigen::Infinity>(), 1e-12 * (1.0 + g.lpNorm<Eigen::Infinity>()));
  const double h = 1e-6;
  for (int j = 0; j < ny; ++j) {
    Eigen::VectorXd yp = y, ym = y;
    yp[j] += h;
    ym[j] -= h;
    sys->Rhs(yp.data(), gp.data());
    sys->Rhs(ym.data(), gm.data());
    const Eigen::VectorXd fd = (gp - gm) / (2.0 * h);
    EXPECT_LT((fd - jac.col(j)).lpNorm<Eigen::Infinity>(),
              kDerivativeTol * (1.0 + jac.lpNorm<Eigen::Infinity>()))
        << "column " << j;
  }

  // u* makes H = r/2 + p^T F stationary (and minimal: W_u > 0), with H written here from the
  // MinimalModel interface alone.
  const Eigen::VectorXd x = y.head(nx), p = y.tail(nx);
  auto hamiltonian = [&](const Eigen::VectorXd& u) {
    Eigen::VectorXd dx;
    model->Rhs(0.0, x, u, &dx);
    const Eigen::VectorXd lambda = model->ReactionForces(0.0, x, u);
    return 0.5 * (u.cwiseProduct(cost.control_weight).dot(u) +
                  lambda.cwiseProduct(cost.lambda_weight).dot(lambda)) +
           p.dot(dx);
  };
  const Eigen::VectorXd us = sys->Control(y.data());
  for (int k = 0; k < sys->nu(); ++k) {
    Eigen::VectorXd up = us, um = us;
    up[k] += 1e-3;
    um[k] -= 1e-3;
    const double hp = hamiltonian(up), hm = hamiltonian(um), h0 = hamiltonian(us);
    EXPECT_LT(std::abs(hp - hm) / 2e-3, 1e-8 * (1.0 + std::abs(h0)));
    EXPECT_GT(hp, h0);
    EXPECT_GT(hm, h0);
  }
  // The running cost is r at u*.
  const Eigen::VectorXd lambda = model->ReactionForces(0.0, x, us);
  EXPECT_NEAR(sys->RunningCost(y.data()),
              us.cwiseProduct(cost.control_weight).dot(us) +
                  lambda.cwiseProduct(cost.lambda_weight).dot(lambda),
              1e-12 * (1.0 + lambda.squaredNorm()));

  // Terminal penalty: gradient and Hessian.
  Eigen::VectorXd grad, gradp, gradm;
  Eigen::MatrixXd hess;
  sys->Terminal(x, &grad, &hess);
  for (int j = 0; j < nx; ++j) {
    Eigen::VectorXd xp = x, xm = x;
    xp[j] += h;
    xm[j] -= h;
    const double fd = (sys->Terminal(xp, &gradp, nullptr) - sys->Terminal(xm, &gradm, nullptr)) /
                      (2.0 * h);
    EXPECT_NEAR(fd, grad[j], kDerivativeTol * (1.0 + grad.lpNorm<Eigen::Infinity>()));
    EXPECT_LT(((gradp - gradm) / (2.0 * h) - hess.col(j)).lpNorm<Eigen::Infinity>(),
              kDerivativeTol * (1.0 + hess.lpNorm<Eigen::Infinity>()));
  }
}

TEST(PontryaginSystem, DerivativesMatchCentralDifferences) {
  for (const char* id : {"SM-1c", "PD-2b", "MP-3b", "CH-3"}) CheckDerivatives(id);
}

// ---- catalogue values (docs/catalogue.md §6), to the digits given there ----

TEST(ReferenceSolver, CatalogueSm1c) {
  const ReferenceSolution& sol = Solved("SM-1c");
  ASSERT_EQ(sol.status, ReferenceStatus::kConverged) << sol.message;
  EXPECT_NEAR(sol.J, 4.1308424976, 5e-11);
  EXPECT_NEAR(sol.u(0, 0), -1.98369, 5e-6);
  EXPECT_NEAR(sol.u(0, sol.t.size() - 1), 1.43385, 5e-6);
}

TEST(ReferenceSolver, CataloguePd2b) {
  const ReferenceSolution& sol = Solved("PD-2b");
  ASSERT_EQ(sol.status, ReferenceStatus::kConverged) << sol.message;
  const int last = static_cast<int>(sol.t.size()) - 1;
  EXPECT_NEAR(sol.J, 4909.7387614, 5e-8);
  EXPECT_NEAR(sol.u(0, 0), 49.6089, 5e-5);
  EXPECT_NEAR(sol.u(0, last), 11.2803, 5e-5);
  EXPECT_NEAR(sol.x(0, last), -0.905, 5e-4);
  // "The reaction-force term dominates."
  EXPECT_GT(sol.J_running, 0.5 * sol.J);
  EXPECT_LE(sol.residual, 1e-10);
}

TEST(ReferenceSolver, CatalogueMp3b) {
  const ReferenceSolution& sol = Solved("MP-3b");
  ASSERT_EQ(sol.status, ReferenceStatus::kConverged) << sol.message;
  const int last = static_cast<int>(sol.t.size()) - 1;
  EXPECT_NEAR(sol.J, 92.147570313, 5e-9);
  EXPECT_NEAR(sol.u(0, 0), 3.8317, 5e-5);
  EXPECT_NEAR(sol.u(1, 0), 9.7612, 5e-5);
  EXPECT_NEAR(sol.u(0, last), 1.5230, 5e-5);
  EXPECT_NEAR(sol.u(1, last), 8.9811, 5e-5);
  EXPECT_LE(sol.residual, 1e-10);
}

// ---- optimality by perturbation: re-simulate u* + eps phi in minimal coordinates ----

// The model with the running cost r/2 appended as a last state, so J(u) = h + z(tf) comes from
// one SimulateMinimal call (no code of the reference solver involved).
class CostAugmented : public MinimalModel {
 public:
  CostAugmented(const MinimalModel& m, const PontryaginCost& c) : m_(m), c_(c) {}
  int nx() const override { return m_.nx() + 1; }
  int nu() const override { return m_.nu(); }
  int nq() const override { return m_.nq(); }
  int nlambda() const override { return m_.nlambda(); }
  void Rhs(double t, const Eigen::VectorXd& x, const Eigen::VectorXd& u,
           Eigen::VectorXd* dx) const override {
    const Eigen::VectorXd xm = x.head(m_.nx());
    Eigen::VectorXd d;
    m_.Rhs(t, xm, u, &d);
    const Eigen::VectorXd lambda = m_.ReactionForces(t, xm, u);
    dx->resize(nx());
    dx->head(m_.nx()) = d;
    (*dx)[m_.nx()] = 0.5 * (u.cwiseProduct(c_.control_weight).dot(u) +
                            lambda.cwiseProduct(c_.lambda_weight).dot(lambda));
  }
  Eigen::VectorXd DescriptorPositions(const Eigen::VectorXd& x) const override {
    return m_.DescriptorPositions(x.head(m_.nx()));
  }
  Eigen::VectorXd DescriptorVelocities(const Eigen::VectorXd& x) const override {
    return m_.DescriptorVelocities(x.head(m_.nx()));
  }
  Eigen::VectorXd ReactionForces(double t, const Eigen::VectorXd& x,
                                 const Eigen::VectorXd& u) const override {
    return m_.ReactionForces(t, x.head(m_.nx()), u);
  }
  double Energy(const Eigen::VectorXd& x) const override { return m_.Energy(x.head(m_.nx())); }

  double Terminal(const Eigen::VectorXd& x) const {
    const Eigen::VectorXd dq = DescriptorPositions(x) - c_.q_target;
    const Eigen::VectorXd dv = DescriptorVelocities(x) - c_.v_target;
    return 0.5 * (dq.cwiseProduct(c_.q_weight).dot(dq) + dv.cwiseProduct(c_.v_weight).dot(dv));
  }

 private:
  const MinimalModel& m_;
  PontryaginCost c_;
};

// Six-point Lagrange interpolation of u on the uniform output grid (error ~ h^6 u^(6)).
Eigen::VectorXd Interpolate(const ReferenceSolution& sol, double t) {
  const int nt = static_cast<int>(sol.t.size());
  const double h = sol.t[1] - sol.t[0];
  int i0 = static_cast<int>(std::floor(t / h)) - 2;
  i0 = std::max(0, std::min(nt - 6, i0));
  Eigen::VectorXd u = Eigen::VectorXd::Zero(sol.u.rows());
  for (int i = i0; i < i0 + 6; ++i) {
    double w = 1.0;
    for (int j = i0; j < i0 + 6; ++j)
      if (j != i) w *= (t - sol.t[j]) / (sol.t[i] - sol.t[j]);
    u += w * sol.u.col(i);
  }
  return u;
}

void CheckPerturbations(const std::string& id) {
  SCOPED_TRACE(id);
  const ReferenceProblem problem = ReferenceProblem::Catalogue(id);
  const ReferenceSolution& sol = Solved(id);
  ASSERT_EQ(sol.status, ReferenceStatus::kConverged) << sol.message;
  const auto model = problem.MakeModel();
  const CostAugmented aug(*model, problem.MakeCost(*model));
  Eigen::VectorXd z0 = Eigen::VectorXd::Zero(aug.nx());
  z0.head(model->nx()) = problem.x0;
  const std::vector<double> times{0.0, problem.tf};
  auto cost = [&](const Eigen::VectorXd& dir, double eps) {
    const MinimalSolution s = SimulateMinimal(
        aug,
        [&](double t) -> Eigen::VectorXd {
          return Interpolate(sol, t) + eps * std::sin(M_PI * t / problem.tf) * dir;
        },
        z0, times, 1e-12, 1e-13);
    EXPECT_TRUE(s.ok);
    const Eigen::VectorXd zf = s.x.col(1);
    return aug.Terminal(zf) + zf[model->nx()];
  };
  const Eigen::VectorXd none = Eigen::VectorXd::Zero(model->nu());
  const double j0 = cost(none, 0.0);
  EXPECT_NEAR(j0, sol.J, 1e-9 * std::max(1.0, sol.J));  // re-simulated u* gives J*
  const double eps = 1e-3;
  const double u_scale = 1.0 + sol.u.lpNorm<Eigen::Infinity>();
  for (int k = 0; k < model->nu(); ++k) {
    Eigen::VectorXd dir = Eigen::VectorXd::Zero(model->nu());
    dir[k] = 1.0;
    const double jp = cost(dir, eps), jm = cost(dir, -eps);
    const double jp2 = cost(dir, 2.0 * eps), jm2 = cost(dir, -2.0 * eps);
    // Fourth-order central differences: J(eps) is a smooth function of the amplitude.
    const double slope = (8.0 * (jp - jm) - (jp2 - jm2)) / (12.0 * eps);
    const double curvature = (jp - 2.0 * j0 + jm) / (eps * eps);
    EXPECT_GT(curvature, 0.0) << "input " << k;  // a minimum along the direction
    // Stationary: the minimiser along the direction, slope / curvature, sits at u* to within
    // 1e-6 of the control's size.
    EXPECT_LT(std::abs(slope) / curvature, 1e-6 * u_scale) << "input " << k;
    std::printf("%s input %d: J(u*) resimulated - J* = %.1e, dJ/deps = %.1e, d2J/deps2 = %.4g\n",
                id.c_str(), k, j0 - sol.J, slope, curvature);
  }
}

TEST(ReferenceSolver, OptimalAgainstPerturbations) {
  for (const char* id : {"SM-1c", "PD-2b", "MP-3b"}) CheckPerturbations(id);
}

// ---- problems whose optimum is u = 0 ----

TEST(ReferenceSolver, ZeroCostProblems) {
  for (const char* id : {"SM-1a", "SM-1b", "PD-2a", "MP-3a"}) {
    SCOPED_TRACE(id);
    const ReferenceProblem problem = ReferenceProblem::Catalogue(id);
    const ReferenceSolution& sol = Solved(id);
    ASSERT_EQ(sol.status, ReferenceStatus::kConverged) << sol.message;
    EXPECT_LT(std::abs(sol.J), 1e-20);
    EXPECT_LT(sol.u.lpNorm<Eigen::Infinity>(), 1e-10);
    EXPECT_LE(sol.residual, 1e-10);
    if (problem.family == ProblemFamily::kSlidingMasses) {
      // SM-1a closed form x = cos(w t) + (2 / w) sin(w t); SM-1b also lambda = 0.
      const double w = std::sqrt(30.0 / 15.0);
      for (size_t k = 0; k < sol.t.size(); ++k)
        EXPECT_NEAR(sol.x(0, k), std::cos(w * sol.t[k]) + 2.0 / w * std::sin(w * sol.t[k]), 1e-10);
      EXPECT_LT(sol.lambda.row(4).lpNorm<Eigen::Infinity>(), 1e-10);
    }
  }
}

// ---- J does not depend on the solver's numerical settings ----

void CheckRefinement(const std::string& id) {
  SCOPED_TRACE(id);
  const ReferenceProblem problem = ReferenceProblem::Catalogue(id);
  const ReferenceSolution& base = Solved(id);
  ASSERT_EQ(base.status, ReferenceStatus::kConverged) << base.message;
  // CVODES tolerances and the boundary residual 10x tighter, warm-started from the nodes.
  ReferenceOptions tight;
  tight.shooting.integrator.rtol /= 10.0;
  tight.shooting.integrator.atol /= 10.0;
  tight.shooting.residual_tol /= 10.0;
  tight.initial_nodes = base.nodes;
  const ReferenceSolution fine = SolveReference(problem, tight);
  ASSERT_EQ(fine.status, ReferenceStatus::kConverged) << fine.message;
  EXPECT_LT(std::abs(fine.J - base.J), kRefinementTol * std::max(1.0, std::abs(base.J)));
  // Twice as many shooting intervals (a different discretisation of the boundary value
  // problem), warm-started from the base solution sampled at the new nodes.
  ReferenceOptions mesh;
  const int k2 = 2 * mesh.shooting.intervals;
  mesh.shooting.intervals = k2;
  mesh.initial_nodes.resize(2 * base.x.rows(), k2);
  for (int k = 0; k < k2; ++k) {
    const int col = k * kFineGrid / k2;
    mesh.initial_nodes.col(k) << base.x.col(col), base.p.col(col);
  }
  const ReferenceSolution remeshed = SolveReference(problem, mesh);
  ASSERT_EQ(remeshed.status, ReferenceStatus::kConverged) << remeshed.message;
  EXPECT_LT(std::abs(remeshed.J - base.J), kRefinementTol * std::max(1.0, std::abs(base.J)));
  Eigen::MatrixXd u_base(base.u.rows(), remeshed.t.size());
  for (size_t k = 0; k < remeshed.t.size(); ++k)
    u_base.col(k) = base.u.col(k * kFineGrid / (remeshed.t.size() - 1));
  EXPECT_LT((remeshed.u - u_base).lpNorm<Eigen::Infinity>(),
            1e-7 * (1.0 + base.u.lpNorm<Eigen::Infinity>()));
  const double scale = std::max(1.0, std::abs(base.J));
  std::printf("%-6s J %.12g: tight %.1e, 2K %.1e (relative), max |du| 2K %.1e; %.3f s\n",
              id.c_str(), base.J, std::abs(fine.J - base.J) / scale,
              std::abs(remeshed.J - base.J) / scale, (remeshed.u - u_base).lpNorm<Eigen::Infinity>(),
              base.wall_seconds);
}

TEST(ReferenceSolver, JIndependentOfTolerancesAndMesh) {
  for (const char* id : {"SM-1a", "SM-1b", "SM-1c", "PD-2a", "PD-2b", "MP-3a", "MP-3b", "CH-2"})
    CheckRefinement(id);
}

TEST(ReferenceSolver, InvalidInputThrows) {
  EXPECT_THROW(ReferenceProblem::Catalogue("XX-1"), common::InputError);
  EXPECT_THROW(ReferenceProblem::Catalogue("CH-0"), common::InputError);
  ReferenceProblem p = ReferenceProblem::Catalogue("PD-2b");
  p.x0 = Eigen::VectorXd::Zero(3);
  EXPECT_THROW(SolveReference(p), common::InputError);
  ReferenceOptions o;
  o.continuation = {0.5, 0.2, 1.0};
  EXPECT_THROW(SolveReference(ReferenceProblem::Catalogue("PD-2b"), o), common::InputError);
}

TEST(ReferenceSolver, NonConvergenceIsAStatus) {
  ReferenceOptions o;
  o.continuation = {1.0};
  o.max_continuation_refinements = 0;
  o.shooting.max_iterations = 1;
  const ReferenceSolution sol = SolveReference(ReferenceProblem::Catalogue("MP-3b"), o);
  EXPECT_EQ(sol.status, ReferenceStatus::kNotConverged);
  EXPECT_FALSE(sol.message.empty());
  EXPECT_GT(sol.residual, o.shooting.residual_tol);
}

}  // namespace
}  // namespace problems
