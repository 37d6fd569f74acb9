#include "problems/reference/collocation_reference.h"

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <cstdio>

#include "common/input_error.h"
#include "problems/reference/collocation_functions.h"
#include "problems/reference/radau_nlp.h"

namespace problems {
namespace {

constexpr int kS = radau::kStages;

std::vector<double> MakeMesh(const CollocationOptions& o) {
  if (!o.mesh.empty()) {
    const std::vector<double>& m = o.mesh;
    bool ok = m.size() >= 2 && m.front() == 0.0 && m.back() == 1.0;
    for (size_t i = 1; ok && i < m.size(); ++i) ok = m[i] > m[i - 1];
    if (!ok)
      throw common::InputError("CollocationOptions", "mesh must increase strictly from 0 to 1");
    return m;
  }
  if (o.intervals < 1) throw common::InputError("CollocationOptions", "intervals must be >= 1");
  std::vector<double> m(o.intervals + 1);
  for (int i = 0; i <= o.intervals; ++i) m[i] = static_cast<double>(i) / o.intervals;
  return m;
}

// Normalised time of every state point m = 3 i + j.
std::vector<double> PointTaus(const std::vector<double>& mesh) {
  const radau::Tableau& tab = radau::Coefficients();
  const int N = static_cast<int>(mesh.size()) - 1;
  std::vector<double> tau(kS * N + 1, 0.0);
  for (int i = 0; i < N; ++i)
    for (int j = 1; j <= kS; ++j)
      tau[kS * i + j] = mesh[i] + tab.c[j - 1] * (mesh[i + 1] - mesh[i]);
  return tau;
}

template <class F>
Eigen::VectorXd Rk4Step(const F& f, const Eigen::VectorXd& x, double k, double h) {
  constexpr int NX = F::kNx, L = F::kLocal;
  auto rhs = [&](const Eigen::VectorXd& s) {
    double y[L] = {}, d[NX];
    for (int a = 0; a < NX; ++a) y[a] = s[a];
    y[L - 1] = k;
    f.Dynamics(y, d);
    return Eigen::VectorXd(Eigen::Map<Eigen::VectorXd>(d, NX));
  };
  const Eigen::VectorXd k1 = rhs(x), k2 = rhs(x + 0.5 * h * k1), k3 = rhs(x + 0.5 * h * k2),
                        k4 = rhs(x + h * k3);
  return x + h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

// The start vector of the NLP from the guess the options ask for.
template <class F>
std::vector<double> StartVector(const RadauNlp<F>& nlp, const CollocationCase& c,
                                const CollocationOptions& o) {
  constexpr int NX = F::kNx, NU = F::kNu;
  std::vector<double> v(nlp.num_variables(), 0.0);
  const std::vector<double> tau = PointTaus(nlp.mesh());
  const int N = nlp.intervals();
  double T = c.tf, k = c.spring_k;
  if (o.warm_start) {
    const CollocationResult& w = *o.warm_start;
    if (c.free_tf) T = std::clamp(w.tf, c.tf_lower, c.tf_upper);
    if (c.free_k) k = std::clamp(w.k, c.k_lower, c.k_upper);
    for (int m = 0; m <= kS * N; ++m) {
      const Eigen::VectorXd x = w.State(tau[m] * w.tf);
      for (int a = 0; a < NX; ++a) v[nlp.XIndex(m) + a] = x[a];
      if (m == 0) continue;
      const Eigen::VectorXd u = w.Control(tau[m] * w.tf);
      for (int a = 0; a < NU; ++a) v[nlp.UIndex(m - 1) + a] = u[a];
    }
  } else {
    CollocationGuess g = o.guess;
    Eigen::VectorXd target(NX);
    const bool has_target = c.terminal_state.size() == NX || c.theta_target.size() == NX / 2;
    if (c.terminal_state.size() == NX) {
      target = c.terminal_state;
    } else if (has_target) {
      target.setZero();
      target.head(NX / 2) = c.theta_target;
    }
    if (g == CollocationGuess::kAuto)
      g = has_target ? CollocationGuess::kStraightLine : CollocationGuess::kFreeMotion;
    if (g == CollocationGuess::kStraightLine && !has_target)
      throw common::InputError("CollocationOptions", "straight-line guess needs a target");
    Eigen::VectorXd x = c.x0;
    for (int m = 0; m <= kS * N; ++m) {
      if (g == CollocationGuess::kStraightLine) {
        x = c.x0 + tau[m] * (target - c.x0);
      } else if (m > 0) {
        const int sub = 8;
        const double h = T * (tau[m] - tau[m - 1]) / sub;
        for (int s = 0; s < sub; ++s) x = Rk4Step(nlp.functions(), x, k, h);
      }
      for (int a = 0; a < NX; ++a) v[nlp.XIndex(m) + a] = x[a];
    }
  }
  for (int a = 0; a < NX; ++a) v[nlp.XIndex(0) + a] = c.x0[a];
  v[nlp.KIndex()] = k;
  v[nlp.TIndex()] = T;
  return v;
}

const char* StatusName(Ipopt::SolverReturn s) {
  switch (s) {
    case Ipopt::SUCCESS: return "SUCCESS";
    case Ipopt::MAXITER_EXCEEDED: return "MAXITER_EXCEEDED";
    case Ipopt::STOP_AT_TINY_STEP: return "STOP_AT_TINY_STEP";
    case Ipopt::STOP_AT_ACCEPTABLE_POINT: return "STOP_AT_ACCEPTABLE_POINT";
    case Ipopt::LOCAL_INFEASIBILITY: return "LOCAL_INFEASIBILITY";
    case Ipopt::DIVERGING_ITERATES: return "DIVERGING_ITERATES";
    case Ipopt::RESTORATION_FAILURE: return "RESTORATION_FAILURE";
    case Ipopt::ERROR_IN_STEP_COMPUTATION: return "ERROR_IN_STEP_COMPUTATION";
    case Ipopt::INVALID_NUMBER_DETECTED: return "INVALID_NUMBER_DETECTED";
    default: return "IPOPT_ERROR";
  }
}

// Mesh, stage states and controls, tf and k of the NLP solution into the result.
template <class F>
void StoreSolution(const RadauNlp<F>& nlp, CollocationResult* r) {
  constexpr int NX = F::kNx, NU = F::kNu;
  const std::vector<double>& v = nlp.solution().x;
  const int N = nlp.intervals();
  r->intervals = N;
  r->mesh = nlp.mesh();
  r->tf = v[nlp.TIndex()];
  r->k = v[nlp.KIndex()];
  r->stage_x.resize(NX, kS * N + 1);
  r->stage_u.resize(NU, kS * N);
  for (int m = 0; m <= kS * N; ++m)
    for (int a = 0; a < NX; ++a) r->stage_x(a, m) = v[nlp.XIndex(m) + a];
  for (int q = 0; q < kS * N; ++q)
    for (int a = 0; a < NU; ++a) r->stage_u(a, q) = v[nlp.UIndex(q) + a];
  r->J = nlp.solution().objective;
}

// The interpolants of interval i at s in [0, 1].
Eigen::VectorXd StateIn(const CollocationResult& r, int i, double s) {
  const auto l = radau::StateBasis(s);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(r.stage_x.rows());
  for (int a = 0; a <= kS; ++a) x += l[a] * r.stage_x.col(kS * i + a);
  return x;
}
Eigen::VectorXd ControlIn(const CollocationResult& r, int i, double s) {
  const auto l = radau::ControlBasis(s);
  Eigen::VectorXd u = Eigen::VectorXd::Zero(r.stage_u.rows());
  for (int k = 0; k < kS; ++k) u += l[k] * r.stage_u.col(kS * i + k);
  return u;
}

// The interval of physical time t and the position s in it.
int IntervalOf(const CollocationResult& r, double t, double* s) {
  const int N = static_cast<int>(r.mesh.size()) - 1;
  const double tau = std::clamp(t / r.tf, 0.0, 1.0);
  const int i = std::clamp(static_cast<int>(std::upper_bound(r.mesh.begin(), r.mesh.end(), tau) -
                                            r.mesh.begin()) - 1, 0, N - 1);
  *s = (tau - r.mesh[i]) / (r.mesh[i + 1] - r.mesh[i]);
  return i;
}

template <class F>
void LocalPoint(const F& f, const Eigen::VectorXd& x, const Eigen::VectorXd& u, double k,
                double* y) {
  for (int a = 0; a < F::kNx; ++a) y[a] = x[a];
  for (int a = 0; a < F::kNu; ++a) y[F::kNx + a] = u[a];
  y[F::kLocal - 1] = k;
}

// Costate and Hamiltonian at the nodes, multipliers, cost parts (header of
// collocation_reference.h for the conventions).
template <class F>
void Multipliers(const RadauNlp<F>& nlp, CollocationResult* r) {
  constexpr int NX = F::kNx, NU = F::kNu, L = F::kLocal;
  const F& f = nlp.functions();
  const CollocationCase& c = f.data();
  const radau::Tableau& tab = radau::Coefficients();
  const std::vector<double>& lam = nlp.solution().lambda;
  const int N = nlp.intervals();
  const double T = r->tf;

  r->node_t.resize(N + 1);
  r->node_x.resize(NX, N + 1);
  r->node_p.resize(NX, N + 1);
  r->node_u.resize(NU, N + 1);
  r->node_H.resize(N + 1);
  for (int i = 0; i <= N; ++i) {
    r->node_t[i] = T * r->mesh[i];
    r->node_x.col(i) = r->stage_x.col(kS * i);
    r->node_u.col(i) = i == 0 ? r->Control(0.0) : Eigen::VectorXd(r->stage_u.col(kS * i - 1));
    for (int a = 0; a < NX; ++a) {
      double p = 0.0;
      if (i < N)
        for (int j = 1; j <= kS; ++j) p -= lam[nlp.DefectRow(i, j) + a];
      r->node_p(a, i) = p;
    }
  }
  // p(tf) = h_x + nu.
  Dual<double, L> y[L];
  double yd[L];
  LocalPoint(f, r->node_x.col(N), Eigen::VectorXd::Zero(NU), r->k, yd);
  for (int a = 0; a < L; ++a) y[a] = Dual<double, L>::Variable(yd[a], a);
  const Dual<double, L> h = f.Terminal(y);
  r->J_terminal = h.v;
  r->terminal_multiplier.resize(0);
  if (c.terminal_state.size() == NX) {
    r->terminal_multiplier.resize(NX);
    for (int a = 0; a < NX; ++a) r->terminal_multiplier[a] = lam[nlp.TerminalRow() + a];
  }
  for (int a = 0; a < NX; ++a)
    r->node_p(a, N) = h.d[a] + (r->terminal_multiplier.size() ? r->terminal_multiplier[a] : 0.0);
  for (int i = 0; i <= N; ++i) {
    LocalPoint(f, r->node_x.col(i), r->node_u.col(i), r->k, yd);
    double fx[NX];
    f.Dynamics(yd, fx);
    double H = c.tf_weight + f.Running(yd);
    for (int a = 0; a < NX; ++a) H += r->node_p(a, i) * fx[a];
    r->node_H[i] = H;
  }

  r->J_running = 0.0;
  r->control_max = r->stage_u.size() ? r->stage_u.cwiseAbs().maxCoeff() : 0.0;
  r->path_t.clear();
  r->path_mu.clear();
  r->path_force.clear();
  r->path_multiplier_integral = 0.0;
  const bool path = c.has_force_bound();
  for (int i = 0; i < N; ++i)
    for (int k = 1; k <= kS; ++k) {
      const double w = T * (r->mesh[i + 1] - r->mesh[i]) * tab.b[k - 1];
      nlp.LoadPoint(nlp.solution().x.data(), i, k, yd);
      r->J_running += w * f.Running(yd);
      if (!path) continue;
      const double nu = lam[nlp.PathRow() + kS * i + k - 1];
      r->path_t.push_back(T * (r->mesh[i] + tab.c[k - 1] * (r->mesh[i + 1] - r->mesh[i])));
      r->path_mu.push_back(nu / w);
      r->path_force.push_back(f.Force(yd));
      r->path_multiplier_integral += nu;
    }
}

// Output grid and the fine-grid maximum of the force interpolant.
template <class F>
void Outputs(const F& f, const CollocationOptions& o, CollocationResult* r) {
  constexpr int L = F::kLocal, NX = F::kNx;
  using Sizes = typename F::Sizes;
  const int n = std::max(2, o.output_points);
  r->t.resize(n);
  r->x.resize(NX, n);
  r->u.resize(F::kNu, n);
  r->lambda.resize(Sizes::nlambda, n);
  r->force.resize(n);
  double y[L], lambda[Sizes::nlambda];
  for (int s = 0; s < n; ++s) {
    const double t = r->tf * s / (n - 1.0);
    r->t[s] = t;
    r->x.col(s) = r->State(t);
    r->u.col(s) = r->Control(t);
    LocalPoint(f, r->x.col(s), r->u.col(s), r->k, y);
    f.Reactions(y, lambda);
    for (int a = 0; a < Sizes::nlambda; ++a) r->lambda(a, s) = lambda[a];
    r->force[s] = f.Force(y);
  }
  r->force_max = -1.0;
  const int per = std::max(1, o.check_points_per_interval);
  for (int i = 0; i + 1 < static_cast<int>(r->mesh.size()); ++i)
    for (int s = 0; s <= per; ++s) {
      const double t = r->tf * (r->mesh[i] + (r->mesh[i + 1] - r->mesh[i]) * s / per);
      // Interval i's own polynomials, also at its ends.
      LocalPoint(f, StateIn(*r, i, double(s) / per), ControlIn(*r, i, double(s) / per), r->k, y);
      const double g = f.Force(y);
      if (g > r->force_max) r->force_max = g, r->force_max_t = t;
    }
}

template <class F>
CollocationResult SolveOnce(const F& functions, const CollocationCase& c,
                            const CollocationOptions& o, const std::vector<double>& mesh) {
  Ipopt::SmartPtr<RadauNlp<F>> nlp = new RadauNlp<F>(functions, mesh, {});
  nlp->set_start(StartVector(*nlp, c, o));

  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetStringValue("sb", "yes");
  app->Options()->SetIntegerValue("print_level", o.print_level);
  app->Options()->SetNumericValue("tol", o.tol);
  app->Options()->SetNumericValue("constr_viol_tol", o.constr_viol_tol);
  app->Options()->SetIntegerValue("max_iter", o.max_iter);
  app->Options()->SetStringValue("mu_strategy", o.mu_strategy);
  app->Options()->SetStringValue("linear_solver", o.linear_solver);
  app->Options()->SetNumericValue("nlp_scaling_max_gradient", o.nlp_scaling_max_gradient);
  app->Options()->SetStringValue("derivative_test", o.derivative_test);
  app->Options()->SetNumericValue("bound_relax_factor", o.bound_relax_factor);
  if (app->Initialize() != Ipopt::Solve_Succeeded)
    throw common::InputError("CollocationOptions", "IPOPT rejected the options");

  const auto start = std::chrono::steady_clock::now();
  const std::clock_t cpu_start = std::clock();
  const Ipopt::ApplicationReturnStatus status = app->OptimizeTNLP(nlp);
  CollocationResult r;
  r.cpu_seconds = static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  r.converged = status == Ipopt::Solve_Succeeded;
  r.status = StatusName(nlp->solution().status);
  r.iterations = Ipopt::IsValid(app->Statistics()) ? app->Statistics()->IterationCount() : 0;
  if (nlp->solution().x.empty()) return r;
  StoreSolution(*nlp, &r);
  Multipliers(*nlp, &r);
  Outputs(functions, o, &r);
  return r;
}

// RK4 on [x, running cost] with the control of interval i at each stage time.
template <class Model>
double ResimulateTyped(const Model& model, const CollocationCase& c, const CollocationResult& r,
                       int substeps) {
  using F = CollocationFunctions<Model>;
  constexpr int NX = F::kNx, L = F::kLocal;
  const F f(model, c);
  using State = Eigen::Matrix<double, NX + 1, 1>;
  auto rhs = [&](int i, double s, const State& z) {
    double y[L];
    LocalPoint(f, z.head(NX), ControlIn(r, i, s), r.k, y);
    State d;
    double fx[NX];
    f.Dynamics(y, fx);
    for (int a = 0; a < NX; ++a) d[a] = fx[a];
    d[NX] = f.Running(y);
    return d;
  };
  State z;
  z.head(NX) = c.x0;
  z[NX] = 0.0;
  for (int i = 0; i + 1 < static_cast<int>(r.mesh.size()); ++i) {
    const double h = r.tf * (r.mesh[i + 1] - r.mesh[i]) / substeps, ds = 1.0 / substeps;
    for (int k = 0; k < substeps; ++k) {
      const double s = k * ds;
      const State k1 = rhs(i, s, z), k2 = rhs(i, s + 0.5 * ds, z + 0.5 * h * k1),
                  k3 = rhs(i, s + 0.5 * ds, z + 0.5 * h * k2), k4 = rhs(i, s + ds, z + h * k3);
      z += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    }
  }
  double y[L];
  LocalPoint(f, z.head(NX), Eigen::VectorXd::Zero(F::kNu), r.k, y);
  return c.tf_weight * r.tf + f.Terminal(y) + z[NX];
}

template <class Model>
CollocationResult SolveTyped(const Model& model, const CollocationCase& c,
                             const CollocationOptions& o) {
  using F = CollocationFunctions<Model>;
  return SolveOnce(F(model, c), c, o, MakeMesh(o));
}

}  // namespace

CollocationResult SolveCollocationReference(const CollocationCase& c,
                                            const CollocationOptions& o) {
  c.Validate();
  switch (c.family) {
    case CollocationFamily::kSlidingMasses:
      return SolveTyped(MinimalSlidingMasses(c.sm.m1, c.sm.k1, c.sm.m2, c.sm.k2, c.gravity), c, o);
    case CollocationFamily::kPendulum:
      return SolveTyped(MinimalPendulum(c.pd.mass, c.pd.half_length, c.gravity), c, o);
    case CollocationFamily::kTwoLinkArm:
      return SolveTyped(MinimalTwoLinkArm(c.mp.m1, c.mp.l1, c.mp.m2, c.mp.l2, c.gravity), c, o);
  }
  throw common::InputError("CollocationCase " + c.id, "unknown family");
}

double ResimulatedCost(const CollocationCase& c, const CollocationResult& r, int substeps) {
  c.Validate();
  if (r.mesh.size() < 2 || r.stage_u.cols() != kS * (static_cast<int>(r.mesh.size()) - 1) ||
      substeps < 1)
    throw common::InputError("ResimulatedCost", "no solution to re-simulate, or substeps < 1");
  switch (c.family) {
    case CollocationFamily::kSlidingMasses:
      return ResimulateTyped(MinimalSlidingMasses(c.sm.m1, c.sm.k1, c.sm.m2, c.sm.k2, c.gravity),
                             c, r, substeps);
    case CollocationFamily::kPendulum:
      return ResimulateTyped(MinimalPendulum(c.pd.mass, c.pd.half_length, c.gravity), c, r,
                             substeps);
    case CollocationFamily::kTwoLinkArm:
      return ResimulateTyped(MinimalTwoLinkArm(c.mp.m1, c.mp.l1, c.mp.m2, c.mp.l2, c.gravity), c,
                             r, substeps);
  }
  throw common::InputError("CollocationCase " + c.id, "unknown family");
}

CollocationResult SolveCollocationReference(const std::string& id, int intervals) {
  CollocationOptions o;
  o.intervals = intervals;
  return SolveCollocationReference(CollocationCase::Catalogue(id), o);
}

Eigen::VectorXd CollocationResult::State(double t) const {
  double s = 0.0;
  const int i = IntervalOf(*this, t, &s);
  return StateIn(*this, i, s);
}

Eigen::VectorXd CollocationResult::Control(double t) const {
  double s = 0.0;
  const int i = IntervalOf(*this, t, &s);
  return ControlIn(*this, i, s);
}

std::string CollocationResult::BriefReport() const {
  char buf[320];
  std::snprintf(buf, sizeof buf,
                "%s N=%d it=%d J=%.12g tf=%.10g k=%.10g H(tf)=%.2e force_max=%.8g (t=%.4f) "
                "path_mult=%.6g %.1f ms",
                status.c_str(), intervals, iterations, J, tf, k,
                node_H.empty() ? 0.0 : node_H.back(), force_max, force_max_t,
                path_multiplier_integral, 1e3 * seconds);
  return buf;
}

}  // namespace problems
