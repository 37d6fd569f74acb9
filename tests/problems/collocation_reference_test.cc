// Tests of the Radau collocation reference (problems/reference/collocation_reference.h):
// derivatives against central differences; the unconstrained problems against the Pontryagin
// reference; and, for the constrained problems, the optimality conditions that can be checked
// without the NLP's own word: mesh convergence of J, the free-tf condition H = 0, Pontryagin's
// H_u = 0 from the costate estimate, every multiplier against a difference quotient of J over
// re-solved perturbed problems, multiplier signs, and the committed reference values.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "common/input_error.h"
#include "problems/reference/collocation_functions.h"
#include "problems/reference/collocation_reference.h"
#include "problems/reference/constrained_references.h"
#include "problems/reference/radau_nlp.h"
#include "problems/reference/solve_reference.h"

namespace problems {
namespace {

// ---- derivatives of the NLP against central differences ----

struct DerivativeErrors {
  double gradient = 0.0, jacobian = 0.0, hessian = 0.0;
};

double RelativeError(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).cwiseAbs().maxCoeff() / std::max(1.0, b.cwiseAbs().maxCoeff());
}

template <class Model>
DerivativeErrors CheckDerivatives(const Model& model, CollocationCase c, int N) {
  using F = CollocationFunctions<Model>;
  if (c.has_force_bound() == false && c.family == CollocationFamily::kTwoLinkArm)
    c.force_bound = 24.0;  // check the path rows on every arm problem
  const F f(model, c);
  std::vector<double> mesh(N + 1);
  for (int i = 0; i <= N; ++i) mesh[i] = std::pow(static_cast<double>(i) / N, 1.2);
  Ipopt::SmartPtr<RadauNlp<F>> nlp = new RadauNlp<F>(f, mesh, {});
  const int n = nlp->num_variables(), m = nlp->num_constraints();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  Eigen::VectorXd v(n), lambda(m);
  for (int i = 0; i < n; ++i) v[i] = 0.5 * uni(rng);
  for (int r = 0; r < m; ++r) lambda[r] = uni(rng);
  v[nlp->KIndex()] = 3.0 + uni(rng);
  v[nlp->TIndex()] = 1.0 + 0.2 * uni(rng);
  const double sigma = 0.7;

  Ipopt::Index nn, mm, nnz_j, nnz_h;
  Ipopt::TNLP::IndexStyleEnum style;
  nlp->get_nlp_info(nn, mm, nnz_j, nnz_h, style);
  std::vector<Ipopt::Index> jr(nnz_j), jc(nnz_j), hr(nnz_h), hc(nnz_h);
  std::vector<double> jv(nnz_j), hv(nnz_h);
  nlp->eval_jac_g(n, nullptr, true, m, nnz_j, jr.data(), jc.data(), nullptr);
  nlp->eval_h(n, nullptr, true, 1.0, m, nullptr, true, nnz_h, hr.data(), hc.data(), nullptr);

  auto gradient = [&](const Eigen::VectorXd& x) {
    Eigen::VectorXd g(n);
    nlp->eval_grad_f(n, x.data(), true, g.data());
    return g;
  };
  auto jacobian = [&](const Eigen::VectorXd& x) {
    nlp->eval_jac_g(n, x.data(), true, m, nnz_j, nullptr, nullptr, jv.data());
    Eigen::MatrixXd J = Eigen::MatrixXd::Zero(m, n);
    for (int e = 0; e < nnz_j; ++e) J(jr[e], jc[e]) += jv[e];
    return J;
  };
  auto objective = [&](const Eigen::VectorXd& x) {
    double o = 0.0;
    nlp->eval_f(n, x.data(), true, o);
    return o;
  };
  auto constraints = [&](const Eigen::VectorXd& x) {
    Eigen::VectorXd g(m);
    nlp->eval_g(n, x.data(), true, m, g.data());
    return g;
  };
  auto lagrangian_gradient = [&](const Eigen::VectorXd& x) -> Eigen::VectorXd {
    return sigma * gradient(x) + jacobian(x).transpose() * lambda;
  };

  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(n, n);
  nlp->eval_h(n, v.data(), true, sigma, m, lambda.data(), true, nnz_h, nullptr, nullptr, hv.data());
  for (int e = 0; e < nnz_h; ++e) {
    EXPECT_GE(hr[e], hc[e]) << "Hessian entries must be in the lower triangle";
    H(hr[e], hc[e]) += hv[e];
    if (hr[e] != hc[e]) H(hc[e], hr[e]) += hv[e];
  }
  const Eigen::VectorXd g0 = gradient(v);
  const Eigen::MatrixXd J0 = jacobian(v);
  Eigen::VectorXd g_fd(n);
  Eigen::MatrixXd J_fd(m, n), H_fd(n, n);
  const double h = 1e-6;
  for (int i = 0; i < n; ++i) {
    Eigen::VectorXd vp = v, vm = v;
    vp[i] += h;
    vm[i] -= h;
    g_fd[i] = (objective(vp) - objective(vm)) / (2 * h);
    J_fd.col(i) = (constraints(vp) - constraints(vm)) / (2 * h);
    H_fd.col(i) = (lagrangian_gradient(vp) - lagrangian_gradient(vm)) / (2 * h);
  }
  return {RelativeError(g0, g_fd), RelativeError(J0, J_fd), RelativeError(H, H_fd)};
}

TEST(CollocationNlp, DerivativesMatchCentralDifferences) {
  for (const char* id : {"SM-1c", "PD-2b", "PD-2c", "PD-2d", "MP-3b", "MP-3c", "MP-3d"}) {
    const CollocationCase c = CollocationCase::Catalogue(id);
    DerivativeErrors e;
    switch (c.family) {
      case CollocationFamily::kSlidingMasses:
        e = CheckDerivatives(MinimalSlidingMasses(c.sm.m1, c.sm.k1, c.sm.m2, c.sm.k2), c, 3);
        break;
      case CollocationFamily::kPendulum:
        e = CheckDerivatives(MinimalPendulum(c.pd.mass, c.pd.half_length), c, 3);
        break;
      case CollocationFamily::kTwoLinkArm:
        e = CheckDerivatives(MinimalTwoLinkArm(c.mp.m1, c.mp.l1, c.mp.m2, c.mp.l2), c, 3);
        break;
    }
    EXPECT_LT(e.gradient, 1e-7) << id;
    EXPECT_LT(e.jacobian, 1e-7) << id;
    EXPECT_LT(e.hessian, 1e-7) << id;
  }
}

// ---- the unconstrained problems against the Pontryagin reference ----

void ExpectMatchesPontryagin(const std::string& id, int intervals) {
  ReferenceOptions ro;
  ro.output_times.clear();
  for (int s = 0; s <= 40; ++s) ro.output_times.push_back(s / 40.0);
  const ReferenceSolution p = SolveReference(ReferenceProblem::Catalogue(id), ro);
  ASSERT_EQ(p.status, ReferenceStatus::kConverged) << p.message;
  CollocationOptions o;
  o.intervals = intervals;
  const CollocationCase c = CollocationCase::Catalogue(id);
  const CollocationResult r = SolveCollocationReference(c, o);
  ASSERT_TRUE(r.converged) << id << " " << r.status;
  EXPECT_NEAR(r.J, p.J, 1e-8 * p.J) << id;
  // The control re-simulated costs what the reference says (and, being a feasible control of
  // the continuous problem, not less).
  const double j_sim = ResimulatedCost(c, r);
  EXPECT_NEAR(j_sim, p.J, 1e-8 * p.J) << id;
  EXPECT_GT(j_sim, p.J * (1.0 - 1e-11)) << id;
  const double u_scale = p.u.cwiseAbs().maxCoeff();
  for (size_t s = 0; s < p.t.size(); ++s) {
    EXPECT_LT((r.Control(p.t[s]) - p.u.col(s)).cwiseAbs().maxCoeff(), 5e-5 * u_scale)
        << id << " u at t = " << p.t[s];
    EXPECT_LT((r.State(p.t[s]) - p.x.col(s)).cwiseAbs().maxCoeff(), 1e-7) << id;
  }
  // The costate estimate at the nodes against Pontryagin's (interpolated between its outputs
  // only at the nodes that coincide with them: every node of a mesh of 40 k intervals).
  for (int i = 0; i <= r.intervals; i += r.intervals / 40) {
    const int s = i / (r.intervals / 40);
    const double p_scale = std::max(1.0, p.p.col(s).cwiseAbs().maxCoeff());
    EXPECT_LT((r.node_p.col(i) - p.p.col(s)).cwiseAbs().maxCoeff(), 1e-5 * p_scale)
        << id << " costate at t = " << r.node_t[i];
  }
}

TEST(CollocationReference, UnconstrainedMatchPontryagin) {
  ExpectMatchesPontryagin("SM-1c", 80);
  ExpectMatchesPontryagin("PD-2b", 80);
  ExpectMatchesPontryagin("MP-3b", 160);
}

// ---- the constrained problems ----

CollocationResult Solve(const CollocationCase& c, int intervals,
                        const CollocationResult* warm = nullptr) {
  CollocationOptions o;
  o.intervals = intervals;
  o.warm_start = warm;
  CollocationResult r = SolveCollocationReference(c, o);
  EXPECT_TRUE(r.converged) << c.id << " N = " << intervals << ": " << r.status;
  return r;
}

// Central difference of J over the problem perturbed by `perturb(c, +-delta)`, each solve
// warm-started from `base`.
template <class Perturb>
double DifferenceOfJ(const CollocationCase& c0, const CollocationResult& base, double delta,
                     Perturb perturb) {
  CollocationCase plus = c0, minus = c0;
  perturb(&plus, delta);
  perturb(&minus, -delta);
  const double jp = Solve(plus, base.intervals, &base).J;
  const double jm = Solve(minus, base.intervals, &base).J;
  return (jp - jm) / (2.0 * delta);
}

// The committed values (constrained_references.h) against fresh solves on N and 2 N intervals
// (N = 40; MP-3c, whose control has a kink where the constrained arc ends, N = 80): the mesh
// study's difference and the distance to the committed J below 1e-7 relative. Quantities that
// the kink limits (the sampled max |u|, the terminal multipliers, H near the kink) to looser
// tolerances there.
TEST(CollocationReference, ConstrainedMeshConvergenceAndCommittedValues) {
  for (const char* id : {"PD-2c", "PD-2d", "MP-3c", "MP-3d"}) {
    const ConstrainedReference* ref = FindConstrainedReference(id);
    ASSERT_NE(ref, nullptr) << id;
    const CollocationCase c = CollocationCase::Catalogue(id);
    const bool kink = c.has_force_bound();
    const int n = kink ? 80 : 40;
    const CollocationResult coarse = Solve(c, n);
    const CollocationResult fine = Solve(c, 2 * n, &coarse);
    EXPECT_LT(std::abs(fine.J - coarse.J), 1e-7 * ref->J) << id;
    EXPECT_LT(std::abs(fine.J - ref->J), 1e-7 * ref->J) << id;
    EXPECT_LT(ref->J_change, 1e-9 * ref->J) << id;
    EXPECT_NEAR(fine.tf, ref->tf, 1e-8) << id;
    EXPECT_NEAR(fine.k, ref->k, 1e-6 * std::max(1.0, ref->k)) << id;
    EXPECT_NEAR(fine.control_max, ref->max_abs_u, 2e-3 * ref->max_abs_u) << id;  // a sampled max
    for (int s = 0; s < 5; ++s) {
      const Eigen::VectorXd u = fine.Control(ref->t_samples[s]);
      for (int j = 0; j < ref->nu; ++j)
        EXPECT_NEAR(u[j], ref->u_samples[s][j], 1e-4 * ref->max_abs_u)
            << id << " u" << j << " at t = " << ref->t_samples[s];
    }
    for (int a = 0; a < fine.terminal_multiplier.size(); ++a)
      EXPECT_NEAR(fine.terminal_multiplier[a], ref->terminal_multiplier[a],
                  (kink ? 1e-3 : 1e-6) * std::max(1.0, std::abs(ref->terminal_multiplier[a])))
          << id << " terminal multiplier " << a;
    EXPECT_NEAR(fine.path_multiplier_integral, ref->path_multiplier_integral, 1e-3) << id;
    // Terminal equalities hold to the NLP's tolerance.
    if (c.terminal_state.size()) {
      EXPECT_LT((fine.node_x.col(fine.intervals) - c.terminal_state).cwiseAbs().maxCoeff(), 1e-10)
          << id;
    }
    // Autonomous problems: H is constant along the extremal (with the path constraint too,
    // mu (g - bound) = 0), so the costate estimate gives the same H at every node.
    const double h_mean = fine.node_H[fine.intervals / 2];
    double h_spread = 0.0;
    for (double h : fine.node_H) h_spread = std::max(h_spread, std::abs(h - h_mean));
    EXPECT_LT(h_spread, (kink ? 2e-4 : 1e-6) * std::max(1.0, std::abs(h_mean))) << id;
  }
}

// PD-2d: free tf. The NLP's stationarity in tf is int H dtau = 0; Pontryagin's condition is
// H(t) = 0 at every t, which the costate estimate must meet at every node, and H_u = 0 where the
// bound is inactive (cw u + p_omega * 3 / (4 m l^2) = 0).
TEST(CollocationReference, Pd2dHamiltonianVanishes) {
  const CollocationCase c = CollocationCase::Catalogue("PD-2d");
  const CollocationResult r = Solve(c, 40);
  for (int i = 0; i <= r.intervals; ++i) EXPECT_LT(std::abs(r.node_H[i]), 1e-6) << "node " << i;
  const double fu = 3.0 / (4.0 * c.pd.mass * c.pd.half_length * c.pd.half_length);
  for (int i = 1; i <= r.intervals; ++i)
    EXPECT_LT(std::abs(c.control_weight * r.node_u(0, i) + r.node_p(1, i) * fu),
              1e-5 * c.control_weight * r.control_max)
        << "H_u at node " << i;
  // The torque limit 150 N m does not bind with this control weight.
  EXPECT_LT(r.control_max, 0.5 * c.control_bound);
}

// PD-2d with a torque limit that binds: tf grows, u saturates, H = 0 still, and Pontryagin's
// minimum principle holds: where |u| is at the limit, the unconstrained minimiser of H lies
// beyond it on the same side; elsewhere H_u = 0.
TEST(CollocationReference, Pd2dWithBindingTorqueLimit) {
  CollocationCase c = CollocationCase::Catalogue("PD-2d");
  c.control_bound = 40.0;
  const CollocationResult r = Solve(c, 40);
  const ConstrainedReference* ref = FindConstrainedReference("PD-2d");
  EXPECT_GT(r.tf, ref->tf);
  EXPECT_NEAR(r.control_max, 40.0, 1e-8);
  const double fu = 3.0 / (4.0 * c.pd.mass * c.pd.half_length * c.pd.half_length);
  int saturated = 0;
  for (int i = 0; i <= r.intervals; ++i) {
    EXPECT_LT(std::abs(r.node_H[i]), 1e-5) << "node " << i;
    if (i == 0) continue;
    const double u = r.node_u(0, i), u_free = -r.node_p(1, i) * fu / c.control_weight;
    if (std::abs(u) > 40.0 - 1e-6) {
      ++saturated;
      EXPECT_GT(u_free * u, 40.0 * (40.0 - 1e-3)) << "node " << i;
    } else if (std::abs(u) < 40.0 - 1.0) {
      EXPECT_NEAR(u, u_free, 1e-3 * 40.0) << "node " << i;
    }
  }
  EXPECT_GT(saturated, 2);
}

// Multipliers against difference quotients of re-solved problems (each perturbed problem is a
// separate NLP, so this does not take the NLP's multipliers on trust).
TEST(CollocationReference, TerminalMultipliersAreSensitivities) {
  for (const char* id : {"PD-2c", "PD-2d"}) {
    const CollocationCase c = CollocationCase::Catalogue(id);
    const CollocationResult r = Solve(c, 40);
    for (int a = 0; a < 2; ++a) {
      const double dj = DifferenceOfJ(c, r, 1e-4, [a](CollocationCase* p, double d) {
        p->terminal_state[a] += d;
      });
      EXPECT_NEAR(dj, -r.terminal_multiplier[a], 1e-5 * std::abs(r.terminal_multiplier[a]) + 1e-6)
          << id << " component " << a;
    }
  }
}

TEST(CollocationReference, Mp3cPathAndTerminalMultipliers) {
  const CollocationCase c = CollocationCase::Catalogue("MP-3c");
  const CollocationResult r = Solve(c, 40);
  // Complementarity and sign: mu >= 0, zero where the force is below the bound.
  ASSERT_EQ(r.path_force.size(), r.path_t.size());
  for (size_t s = 0; s < r.path_t.size(); ++s) {
    EXPECT_GE(r.path_mu[s], -1e-8) << "t = " << r.path_t[s];
    if (r.path_mu[s] > 1e-6) {
      EXPECT_NEAR(r.path_force[s], c.force_bound, 1e-9);
    }
  }
  EXPECT_GT(r.path_multiplier_integral, 1.0);
  // The arc starts at t = 0 (the unconstrained optimum starts at 25.9 N) and ends near 0.616 s.
  const ConstrainedReference* ref = FindConstrainedReference("MP-3c");
  EXPECT_GT(r.path_mu.front(), 1.0);
  double arc_end = 0.0;
  for (size_t s = 0; s < r.path_t.size(); ++s)
    if (r.path_mu[s] > 1e-6) arc_end = r.path_t[s];
  EXPECT_NEAR(arc_end, ref->arc_end, 0.03);
  const double dj_dbound = DifferenceOfJ(c, r, 0.01, [](CollocationCase* p, double d) {
    p->force_bound += d;
  });
  EXPECT_NEAR(dj_dbound, -r.path_multiplier_integral, 2e-4 * r.path_multiplier_integral);
  const double dj_dtheta = DifferenceOfJ(c, r, 1e-4, [](CollocationCase* p, double d) {
    p->terminal_state[0] += d;
  });
  EXPECT_NEAR(dj_dtheta, -r.terminal_multiplier[0], 1e-5 * std::abs(r.terminal_multiplier[0]));
}

// MP-3c: the force at every collocation point within the bound; between them the interpolant
// exceeds it only in the interval where the arc ends, by less on a finer mesh.
TEST(CollocationReference, Mp3cForceBound) {
  const CollocationCase c = CollocationCase::Catalogue("MP-3c");
  const CollocationResult coarse = Solve(c, 20);
  const CollocationResult fine = Solve(c, 40, &coarse);
  for (const CollocationResult* r : {&coarse, &fine}) {
    for (double f : r->path_force) EXPECT_LT(f, c.force_bound + 1e-9);
    EXPECT_GT(r->force_max, c.force_bound - 1e-6);
  }
  EXPECT_LT(fine.force_max - c.force_bound, 0.5 * (coarse.force_max - c.force_bound));
  EXPECT_LT(fine.force_max, c.force_bound * 1.005);
}

// MP-3d: k is an interior optimum: with k fixed at k* +- dk the (re-solved) J is larger and
// its central difference vanishes.
TEST(CollocationReference, Mp3dStiffnessIsStationary) {
  const CollocationCase c = CollocationCase::Catalogue("MP-3d");
  const CollocationResult r = Solve(c, 40);
  EXPECT_GT(r.k, c.k_lower + 1.0);
  EXPECT_LT(r.k, c.k_upper - 1.0);
  CollocationCase fixed = c;
  fixed.free_k = false;
  const double dk = 0.05;
  fixed.spring_k = r.k + dk;
  const double jp = Solve(fixed, 40, &r).J;
  fixed.spring_k = r.k - dk;
  const double jm = Solve(fixed, 40, &r).J;
  EXPECT_GT(jp, r.J);
  EXPECT_GT(jm, r.J);
  // J(k* + dk) - J(k*) ~ J'' dk^2 / 2: the slope's difference quotient is O(dk^2) J''' small.
  const double curvature = (jp + jm - 2.0 * r.J) / (dk * dk);
  EXPECT_GT(curvature, 0.0);
  EXPECT_LT(std::abs(jp - jm) / (2.0 * dk), 1e-3 * curvature * dk);
  // k = 0 is MP-3b: the spring lowers J from 92.15 to 43.03.
  EXPECT_LT(r.J, 0.5 * 92.1475703132);
}

TEST(CollocationReference, InvalidInputThrows) {
  EXPECT_THROW(CollocationCase::Catalogue("PD-9"), common::InputError);
  CollocationCase c = CollocationCase::Catalogue("PD-2c");
  c.terminal_state = Eigen::VectorXd::Zero(3);
  EXPECT_THROW(SolveCollocationReference(c), common::InputError);
  c = CollocationCase::Catalogue("PD-2d");
  c.tf_lower = 2.0;  // start tf 1 below the lower bound
  EXPECT_THROW(SolveCollocationReference(c), common::InputError);
  c = CollocationCase::Catalogue("MP-3d");
  c.k_upper = -1.0;
  EXPECT_THROW(SolveCollocationReference(c), common::InputError);
  CollocationOptions o;
  o.intervals = 0;
  EXPECT_THROW(SolveCollocationReference(CollocationCase::Catalogue("PD-2b"), o),
               common::InputError);
  o.intervals = 10;
  o.mesh = {0.0, 0.6, 0.5, 1.0};
  EXPECT_THROW(SolveCollocationReference(CollocationCase::Catalogue("PD-2b"), o),
               common::InputError);
}

// The reference chain of constrained_references.h: uniform meshes, each solve warm-started
// from the previous one.
std::vector<CollocationResult> ReferenceChain(const std::string& id) {
  std::vector<int> grids = {80, 160, 320};
  if (id == "MP-3c") grids.push_back(640);
  std::vector<CollocationResult> chain;
  chain.reserve(grids.size());
  for (int n : grids) {
    CollocationOptions o;
    o.intervals = n;
    o.warm_start = chain.empty() ? nullptr : &chain.back();
    chain.push_back(SolveCollocationReference(CollocationCase::Catalogue(id), o));
  }
  return chain;
}

std::vector<double> SampleTimes(double tf) {
  return {0.0, 0.25 * tf, 0.5 * tf, 0.75 * tf, tf};
}

TEST(CollocationReference, DISABLED_PrintReferenceTable) {
  for (const char* id : {"PD-2c", "PD-2d", "MP-3c", "MP-3d"}) {
    const std::vector<CollocationResult> chain = ReferenceChain(id);
    for (const CollocationResult& r : chain) std::printf("// %s %s\n", id, r.BriefReport().c_str());
    const CollocationResult& r = chain.back();
    const double change = std::abs(r.J - chain[chain.size() - 2].J);
    double arc_end = 0.0;
    for (size_t s = 0; s < r.path_t.size(); ++s)
      if (r.path_mu[s] > 1e-8) arc_end = r.path_t[s];
    std::printf("    {\"%s\", %.13g, %.2g, %d, %.13g, %.13g, %d,\n     {", id, r.J, change,
                r.intervals, r.tf, r.k, static_cast<int>(r.u.rows()));
    const std::vector<double> ts = SampleTimes(r.tf);
    for (double t : ts) std::printf("%.13g, ", t);
    std::printf("},\n     {");
    for (double t : ts) {
      const Eigen::VectorXd u = r.Control(t);
      std::printf("{%.12g, %.12g}, ", u[0], u.size() > 1 ? u[1] : 0.0);
    }
    std::printf("},\n     {");
    for (int a = 0; a < 4; ++a)
      std::printf("%.12g, ", a < r.terminal_multiplier.size() ? r.terminal_multiplier[a] : 0.0);
    std::printf("},\n     %.12g, %.8g, %.12g},\n", r.path_multiplier_integral, arc_end,
                r.control_max);
    std::printf("// mesh study:");
    for (const CollocationResult& c : chain) std::printf(" N=%d J=%.13g;", c.intervals, c.J);
    std::printf(" H(tf) = %.3e, force_max (fine grid) = %.9g at %.5f\n", r.node_H.back(),
                r.force_max, r.force_max_t);
  }
}

}  // namespace
}  // namespace problems
