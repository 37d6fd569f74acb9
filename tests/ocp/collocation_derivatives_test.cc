// The lifted transcription's NLP (ocp/collocation/collocation_nlp.h): its gradient, constraint
// Jacobian and Hessian of the Lagrangian against central differences of its own values, at a
// perturbed point with non-zero mu and random multipliers, on models with revolute,
// translational and linear joints and springs; and the Radau IIA rule's exactness.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "dae/forward_integrator.h"
#include "ocp/collocation/collocation_nlp.h"
#include "ocp/collocation/radau_iia.h"
#include "testing/catalogue_problems.h"

namespace ocp {
namespace collocation {
namespace {

// Central differences with step 1e-6 on O(1)-O(100) functions: truncation ~1e-10 relative,
// rounding ~1e-9; a wrong block is O(1).
constexpr double kStep = 1e-6;
constexpr double kTolerance = 1e-6;

Eigen::VectorXd RandomVector(int n, double scale, std::mt19937* rng) {
  std::uniform_real_distribution<> d(-scale, scale);
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) v[i] = d(*rng);
  return v;
}

Eigen::MatrixXd Dense(int rows, int cols, const std::vector<int>& r, const std::vector<int>& c,
                      const std::vector<double>& v) {
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(rows, cols);
  for (size_t k = 0; k < v.size(); ++k) m(r[k], c[k]) += v[k];
  return m;
}

struct Fixture {
  Problem problem;
  std::unique_ptr<CollocationNlp> nlp;
  Eigen::VectorXd x;
};

// A nonlinear terminal function of the pendulum's final state (rod: x, y, theta = q[0..2]):
// g = x omega + sin(theta)^2 + vy, with its exact gradient.
TerminalConstraint MixedTerminal() {
  TerminalConstraint c;
  c.name = "mixed";
  c.lower = -50.0;
  c.upper = 50.0;
  c.g = [](const Eigen::VectorXd& q, const Eigen::VectorXd& v, Eigen::VectorXd* gq,
           Eigen::VectorXd* gv) {
    if (gq) {
      *gq = Eigen::VectorXd::Zero(q.size());
      *gv = Eigen::VectorXd::Zero(v.size());
      (*gq)[0] = v[2];
      (*gq)[2] = 2.0 * std::sin(q[2]) * std::cos(q[2]);
      (*gv)[2] = q[0];
      (*gv)[1] = 1.0;
    }
    return q[0] * v[2] + std::pow(std::sin(q[2]), 2) + v[1];
  };
  return c;
}

TerminalConstraint AngleTerminal() {
  TerminalConstraint c;
  c.name = "theta_end";
  c.lower = c.upper = -1.57;
  c.g = [](const Eigen::VectorXd& q, const Eigen::VectorXd& v, Eigen::VectorXd* gq,
           Eigen::VectorXd* gv) {
    if (gq) {
      *gq = Eigen::VectorXd::Unit(q.size(), 2);
      *gv = Eigen::VectorXd::Zero(v.size());
    }
    return q[2];
  };
  return c;
}

// A path constraint on the pendulum using t, q, v, lambda and u, and an integral constraint.
PathConstraint MixedPath() {
  PathConstraint c;
  c.name = "force";
  c.upper = 100.0;
  c.g = [](double t, const Eigen::VectorXd& q, const Eigen::VectorXd& v, const Eigen::VectorXd& l,
           const Eigen::VectorXd& u, Eigen::VectorXd* gq, Eigen::VectorXd* gv, Eigen::VectorXd* gl,
           Eigen::VectorXd* gu) {
    const double norm = std::sqrt(l[0] * l[0] + l[1] * l[1] + 1.0);
    if (gq) {
      *gq = Eigen::VectorXd::Zero(q.size());
      *gv = Eigen::VectorXd::Zero(v.size());
      *gl = Eigen::VectorXd::Zero(l.size());
      *gu = Eigen::VectorXd::Zero(u.size());
      (*gl)[0] = l[0] / norm;
      (*gl)[1] = l[1] / norm;
      (*gu)[0] = 0.2 * u[0];
      (*gq)[2] = 0.01 * t * v[2];
      (*gv)[2] = 0.01 * t * q[2];
    }
    return norm + 0.1 * u[0] * u[0] + 0.01 * t * q[2] * v[2];
  };
  return c;
}

IntegralConstraint MixedIntegral() {
  IntegralConstraint c;
  c.name = "work";
  c.lower = -1e3;
  c.upper = 1e3;
  c.g = [](const Eigen::VectorXd& q, const Eigen::VectorXd& v, const Eigen::VectorXd& l,
           const Eigen::VectorXd& u, Eigen::VectorXd* gq, Eigen::VectorXd* gv, Eigen::VectorXd* gl,
           Eigen::VectorXd* gu) {
    if (gq) {
      *gq = Eigen::VectorXd::Zero(q.size());
      *gv = Eigen::VectorXd::Zero(v.size());
      *gl = Eigen::VectorXd::Zero(l.size());
      *gu = Eigen::VectorXd::Zero(u.size());
      (*gl)[0] = u[0];
      (*gu)[0] = l[0];
      (*gq)[2] = 2.0 * q[2];
      (*gv)[0] = std::cos(v[0]);
    }
    return l[0] * u[0] + q[2] * q[2] + std::sin(v[0]);
  };
  return c;
}

// With terminal constraints (terminal = true: the pendulum's two above) and a free tf.
Fixture Make(const std::string& id, ControlKind kind, int intervals, int subintervals,
             bool terminal = false, FreeFinalTime free_tf = {}) {
  Fixture f;
  f.problem = MakeCatalogueProblem(id, kind, intervals);
  if (terminal) f.problem.terminal_constraints = {AngleTerminal(), MixedTerminal()};
  if (terminal && !free_tf.free) {
    f.problem.path_constraints = {MixedPath()};
    f.problem.integral_constraints = {MixedIntegral()};
  }
  f.problem.final_time_weight = free_tf.free ? 0.5 : 0.0;
  dae::ForwardIntegrator forward(*f.problem.model, dae::IntegratorOptions());
  const ControlParameterization p = f.problem.MakeParameterization();
  const ParameterizedControl u(p, f.problem.InitialCoefficients());
  const dae::ConsistentState x0 = forward.MakeConsistent(
      f.problem.t0, f.problem.InitialPositions(), f.problem.InitialVelocities(), u,
      f.problem.held_q, f.problem.held_v, f.problem.max_initial_correction);
  f.nlp = std::make_unique<CollocationNlp>(f.problem, CollocationMesh::Uniform(p, subintervals), x0,
                                           free_tf);
  const int n = f.nlp->num_points();
  std::mt19937 rng(3);
  f.x = f.nlp->Pack(x0.q.replicate(1, n), x0.v.replicate(1, n), x0.lambda.replicate(1, n),
                    f.problem.InitialCoefficients());
  f.x += RandomVector(f.nlp->num_variables(), 0.3, &rng);
  return f;
}

void ExpectDerivatives(const std::string& id, ControlKind kind, bool terminal = false,
                       FreeFinalTime free_tf = {}) {
  Fixture f = Make(id, kind, 3, 2, terminal, free_tf);
  CollocationNlp& nlp = *f.nlp;
  const int n = nlp.num_variables(), m = nlp.num_constraints();
  std::mt19937 rng(5);
  const Eigen::VectorXd y = RandomVector(m, 1.0, &rng);
  const double sigma = 0.7;

  Eigen::VectorXd grad;
  nlp.ObjectiveGradient(f.x, &grad);
  std::vector<double> jv(nlp.JacobianRows().size()), hv(nlp.HessianRows().size());
  nlp.JacobianValues(f.x, jv.data());
  nlp.HessianValues(f.x, sigma, y, hv.data());
  const Eigen::MatrixXd jac = Dense(m, n, nlp.JacobianRows(), nlp.JacobianCols(), jv);
  Eigen::MatrixXd hess = Dense(n, n, nlp.HessianRows(), nlp.HessianCols(), hv);
  for (size_t k = 0; k < hv.size(); ++k)
    ASSERT_GE(nlp.HessianRows()[k], nlp.HessianCols()[k]) << "Hessian entry above the diagonal";
  hess = hess + hess.transpose() - Eigen::MatrixXd(hess.diagonal().asDiagonal());

  Eigen::MatrixXd jac_num(m, n), hess_num(n, n);
  Eigen::VectorXd grad_num(n);
  auto lagrangian_gradient = [&](const Eigen::VectorXd& x) {
    Eigen::VectorXd g;
    nlp.ObjectiveGradient(x, &g);
    std::vector<double> v(nlp.JacobianRows().size());
    nlp.JacobianValues(x, v.data());
    return Eigen::VectorXd(sigma * g +
                           Dense(m, n, nlp.JacobianRows(), nlp.JacobianCols(), v).transpose() * y);
  };
  for (int k = 0; k < n; ++k) {
    Eigen::VectorXd xp = f.x, xm = f.x, gp, gm;
    xp[k] += kStep;
    xm[k] -= kStep;
    grad_num[k] = (nlp.Objective(xp) - nlp.Objective(xm)) / (2 * kStep);
    nlp.Constraints(xp, &gp);
    nlp.Constraints(xm, &gm);
    jac_num.col(k) = (gp - gm) / (2 * kStep);
    hess_num.col(k) = (lagrangian_gradient(xp) - lagrangian_gradient(xm)) / (2 * kStep);
  }
  const double gscale = std::max(1.0, grad_num.cwiseAbs().maxCoeff());
  const double jscale = std::max(1.0, jac_num.cwiseAbs().maxCoeff());
  const double hscale = std::max(1.0, hess_num.cwiseAbs().maxCoeff());
  EXPECT_LT((grad - grad_num).cwiseAbs().maxCoeff() / gscale, kTolerance) << id;
  Eigen::Index r, c;
  const double jerr = (jac - jac_num).cwiseAbs().maxCoeff(&r, &c) / jscale;
  EXPECT_LT(jerr, kTolerance) << id << ": Jacobian (" << r << ", " << c << ") " << jac(r, c)
                              << " vs " << jac_num(r, c);
  const double herr = (hess - hess_num).cwiseAbs().maxCoeff(&r, &c) / hscale;
  EXPECT_LT(herr, kTolerance) << id << ": Hessian (" << r << ", " << c << ") " << hess(r, c)
                              << " vs " << hess_num(r, c);
  // The pattern holds every entry the differences see.
  const Eigen::MatrixXd pattern = Dense(m, n, nlp.JacobianRows(), nlp.JacobianCols(),
                                        std::vector<double>(jv.size(), 1.0));
  EXPECT_EQ(((pattern.array() == 0.0) && (jac_num.array().abs() > 1e-6 * jscale)).count(), 0);
}

TEST(CollocationDerivatives, Pendulum) { ExpectDerivatives("PD-2b", ControlKind::kCubicSpline); }
TEST(CollocationDerivatives, SlidingMasses) {
  ExpectDerivatives("SM-1c", ControlKind::kPiecewiseLinear);
}
TEST(CollocationDerivatives, Manipulator) {
  ExpectDerivatives("MP-3b", ControlKind::kPiecewiseConstant);
}
// The terminal, path and integral constraint rows (their Hessians: central differences of the
// exact gradients; the path row at t0 with the augmented system's lambda) and the free final
// time's column (every h_i scales with tf - t0), with the final_time cost term.
TEST(CollocationDerivatives, TerminalConstraintsAndFreeFinalTime) {
  ExpectDerivatives("PD-2b", ControlKind::kCubicSpline, true);
  FreeFinalTime free_tf;
  free_tf.free = true;
  free_tf.lower = 0.2;
  free_tf.upper = 3.0;
  ExpectDerivatives("PD-2b", ControlKind::kCubicSpline, true, free_tf);
  ExpectDerivatives("MP-3b", ControlKind::kPiecewiseConstant, false, free_tf);
}
TEST(CollocationDerivatives, Chain) { ExpectDerivatives("CH-4", ControlKind::kCubicSpline); }

// Radau IIA with 3 stages integrates polynomials of degree 4 exactly (order 2s - 1 = 5) and
// differentiates cubics exactly.
TEST(RadauIIA, QuadratureAndDifferentiation) {
  const RadauIIA& r = Radau();
  for (int p = 0; p <= 4; ++p) {
    double sum = 0.0;
    for (int j = 0; j < 3; ++j) sum += r.b[j] * std::pow(r.c[j], p);
    EXPECT_NEAR(sum, 1.0 / (p + 1), 1e-15) << p;
  }
  for (int p = 0; p <= 3; ++p)
    for (int j = 0; j < 3; ++j) {
      double d = 0.0;
      for (int k = 0; k < 4; ++k) d += r.D(j, k) * std::pow(r.tau[k], p);
      EXPECT_NEAR(d, p * std::pow(r.c[j], std::max(p - 1, 0)) * (p > 0), 1e-12) << p;
    }
}

}  // namespace
}  // namespace collocation
}  // namespace ocp
