#include "ocp/adjoint/adjoint_solver.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>

#include <idas/idas.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include "common/deadline.h"
#include "dae/idas_util.h"
#include "common/input_error.h"

namespace ocp {

namespace {
std::string Num(double x) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.6g", x);
  return buf;
}
}  // namespace

namespace {
constexpr int kAttempts = 3;  // first-step strategies per backward segment
}  // namespace

struct AdjointSolver::Impl {
  Impl(dae::ForwardIntegrator* f, const CostFunctional& c, const ControlParameterization& p,
       const AdjointOptions& o)
      : forward(f), cost(c), param(p), options(o),
        adjoint(f->model(), f->options().formulation, c), projector(&adjoint) {}

  // One backward problem per forward segment (per IDAS memory).
  struct Segment {
    Impl* owner = nullptr;
    int k = 0;
    // Control pieces on this segment: first_piece .. first_piece + breakpoints.size(); the
    // quadratures cover the basis functions first_basis .. first_basis + nquad / nu - 1.
    int first_piece = 0;
    std::vector<double> breakpoints;  // continuous breakpoints inside (no restart there)
    int first_basis = 0;
    int nquad = 0;
    int PieceAt(double t) const {
      return first_piece +
             static_cast<int>(std::upper_bound(breakpoints.begin(), breakpoints.end(), t) -
                              breakpoints.begin());
    }
    int last_piece() const { return first_piece + static_cast<int>(breakpoints.size()); }
    void* mem = nullptr;  // the forward memory the backward problem was created on
    int which = -1;
    bool quad_initialized = false;
    dae::NVectorPtr yB, ypB, qB, idB, atolB, dky;
    dae::SunMatrixPtr A;
    dae::SunLinearSolverPtr ls;
    dae::IdaErrorLog log;  // of the backward IDAS memory
    double h0 = 0.0;       // initial step of the current backward solve
    int quad_size = -1;    // size of the backward quadrature IDAS holds (-1: none)
    // The gradient integral by Gauss-Legendre on every backward step from IDAS's dense output,
    // unless AdjointOptions::quadrature_error_control asks for IDAS's quadrature.
    bool gauss() const { return !owner->options.quadrature_error_control; }
  };

  dae::ForwardIntegrator* forward;
  const CostFunctional& cost;
  const ControlParameterization& param;
  AdjointOptions options;
  AdjointDae adjoint;
  AdjointProjector projector;
  std::vector<std::unique_ptr<Segment>> segments;
  const dae::ControlFunction* control = nullptr;
  std::string callback_error;
  Eigen::VectorXd u, quad_r;
  common::Deadline deadline;

  // attempt 0, 1, 2: the preferred first step, the other strategy, a thousand times smaller.
  std::string Prepare(Segment* s, const ProjectedAdjoint& start, double t_end, double scale,
                      int attempt);
  // The forward point (blocks, augmented lambda, cost gradient) at t, evaluated once: IDAS calls
  // the residual for every Newton iteration and the Jacobian at the same t with the same
  // interpolated forward solution.
  void SetForwardPoint(double t, int segment, N_Vector yy) {
    const auto y = dae::AsEigen(yy);
    if (cache_valid && t == cache_t && segment == cache_segment && y == cache_y) return;
    control->Eval(t, segment, &u, nullptr);
    adjoint.SetForwardPoint(N_VGetArrayPointer(yy), u);
    cache_valid = true;
    cache_t = t;
    cache_segment = segment;
    cache_y = y;
  }
  bool cache_valid = false;
  double cache_t = 0.0;
  int cache_segment = -1;
  Eigen::VectorXd cache_y;

  static int Residual(double t, N_Vector yy, N_Vector yp, N_Vector yB, N_Vector ypB, N_Vector rrB,
                      void* user_data);
  static int Jacobian(double t, double cj, N_Vector yy, N_Vector yp, N_Vector yB, N_Vector ypB,
                      N_Vector rrB, SUNMatrix J, void* user_data, N_Vector, N_Vector, N_Vector);
  static int QuadratureRhs(double t, N_Vector yy, N_Vector yp, N_Vector yB, N_Vector ypB,
                           N_Vector rhsQB, void* user_data);
  // Error weights of the backward problem (IDAWFtolerances on the backward IDAS memory), the
  // mirror of the forward's: w = 1 / (rtol |a| + atol), and with scale_weights_by_step the
  // higher-index components scaled by (h / T)^k (GGL: a_lambda, a_mu with k = 1; index 3: a_q
  // with k = 1, a_lambda with k = 2). Without it IDAS's first backward steps (~1e-11) meet a
  // Newton matrix conditioned like 1/h^2 and do not converge.
  static int ErrorWeights(N_Vector y, N_Vector ewt, void* user_data);
  double rtol = 0.0, horizon = 1.0;
  static thread_local Segment* current;  // the backward problem being integrated
};

thread_local AdjointSolver::Impl::Segment* AdjointSolver::Impl::current = nullptr;

int AdjointSolver::Impl::ErrorWeights(N_Vector y, N_Vector ewt, void*) {
  Segment* s = current;
  if (!s) return -1;
  const Impl& m = *s->owner;
  const auto yy = dae::AsEigen(y), at = dae::AsEigen(s->atolB.get());
  auto w = dae::AsEigen(ewt);
  w = 1.0 / (m.rtol * yy.array().abs() + at.array());
  if (m.forward->options().scale_weights_by_step) {
    // Before the first step IDAS's current step is stale (0, or the last solve's): use h0.
    void* bmem = IDAGetAdjIDABmem(s->mem, s->which);
    long steps = 0;
    IDAGetNumSteps(bmem, &steps);
    double h = s->h0;
    if (steps > 0) IDAGetCurrentStep(bmem, &h);
    const double r = std::min(1.0, std::abs(h) / m.horizon);
    const int nq = m.adjoint.nq(), nl = m.adjoint.nlambda();
    if (m.adjoint.ggl()) {
      w.segment(2 * nq, 2 * nl) *= r;
    } else {
      w.segment(0, nq) *= r;
      w.segment(2 * nq, nl) *= r * r;
    }
  }
  return 0;
}

// ---- callbacks (no exception may cross IDAS) -------------------------------------------------

int AdjointSolver::Impl::Residual(double t, N_Vector yy, N_Vector, N_Vector yB, N_Vector ypB,
                                  N_Vector rrB, void* user_data) {
  auto* s = static_cast<Segment*>(user_data);
  Impl& m = *s->owner;
  if (m.deadline.PassedAt(t)) return -1;
  try {
    m.SetForwardPoint(t, s->PieceAt(t), yy);
    m.adjoint.Residual(N_VGetArrayPointer(yB), N_VGetArrayPointer(ypB), N_VGetArrayPointer(rrB));
    return dae::AsEigen(rrB).allFinite() ? 0 : 1;
  } catch (const std::exception& e) {
    m.callback_error = std::string("adjoint residual at t = ") + Num(t) + ": " + e.what();
    return -1;
  }
}

int AdjointSolver::Impl::Jacobian(double t, double cj, N_Vector yy, N_Vector, N_Vector, N_Vector,
                                  N_Vector, SUNMatrix J, void* user_data, N_Vector, N_Vector,
                                  N_Vector) {
  auto* s = static_cast<Segment*>(user_data);
  Impl& m = *s->owner;
  try {
    m.SetForwardPoint(t, s->PieceAt(t), yy);
    std::string error;
    if (!m.adjoint.FillJacobian(cj, J, &error)) {
      m.callback_error = "adjoint Jacobian: " + error;
      return -1;
    }
    return 0;
  } catch (const std::exception& e) {
    m.callback_error = std::string("adjoint Jacobian at t = ") + Num(t) + ": " + e.what();
    return -1;
  }
}

int AdjointSolver::Impl::QuadratureRhs(double t, N_Vector yy, N_Vector, N_Vector yB, N_Vector,
                                       N_Vector rhsQB, void* user_data) {
  auto* s = static_cast<Segment*>(user_data);
  Impl& m = *s->owner;
  try {
    const int nq = m.adjoint.nq(), nu = m.param.nu();
    const Eigen::Map<const Eigen::VectorXd> a_v(N_VGetArrayPointer(yB) + nq, nq);
    // The adjoint part -B^T a_v of the stationarity integrand g_u - B^T a_v (F_u = -B in F2),
    // times the active basis functions; the g_u part is exact (ControlTermsGradient).
    Eigen::VectorXd& r = m.quad_r;  // workspace: no allocation per call
    r.noalias() = -(m.adjoint.model().input_matrix().transpose() * a_v);
    double phi[kMaxActiveBasis];
    const int piece = s->PieceAt(t);
    m.param.BasisValues(t, piece, phi);
    auto out = dae::AsEigen(rhsQB);
    out.setZero();
    const int local = m.param.first_basis(piece) - s->first_basis;
    for (int i = 0; i < m.param.num_active(); ++i) out.segment((local + i) * nu, nu) = -phi[i] * r;
    return out.allFinite() ? 0 : 1;
  } catch (const std::exception& e) {
    m.callback_error = std::string("gradient quadrature at t = ") + Num(t) + ": " + e.what();
    return -1;
  }
}

// ---- set-up of one backward problem ----------------------------------------------------------

std::string AdjointSolver::Impl::Prepare(Segment* s, const ProjectedAdjoint& start, double t_end,
                                         double scale, int attempt) {
  void* mem = forward->segment_memory(s->k);
  const int n = adjoint.size(), nq = adjoint.nq();
  const int nquad = s->nquad;
  const dae::IntegratorOptions& fo = forward->options();
  const double rtol = options.rtol > 0.0 ? options.rtol : fo.rtol;
  const double atol = (options.atol > 0.0 ? options.atol : fo.atol) * scale;
  std::string err;
  auto check = [&](int flag, const char* call) {
    err = dae::IdaCheck(flag, call);
    return err.empty();
  };

  if (s->mem != mem || s->which < 0) {
    // First use on this forward memory.
    // The forward's context: the backward problem lives inside the forward IDAS memory.
    SUNContext c = forward->sun_context();
    s->mem = mem;
    s->yB = dae::MakeNVector(n, c);
    s->ypB = dae::MakeNVector(n, c);
    s->idB = dae::MakeNVector(n, c);
    s->atolB = dae::MakeNVector(n, c);
    s->dky = dae::MakeNVector(n, c);
    s->qB = dae::MakeNVector(nquad, c);
    dae::AsEigen(s->yB.get()) = start.a;
    dae::AsEigen(s->ypB.get()) = start.a_dot;
    if (!check(IDACreateB(mem, &s->which), "IDACreateB")) return err;
    if (!check(IDAInitB(mem, s->which, &Impl::Residual, t_end, s->yB.get(), s->ypB.get()),
               "IDAInitB"))
      return err;
    s->log.Attach(IDAGetAdjIDABmem(mem, s->which));
    if (!check(IDASetUserDataB(mem, s->which, s), "IDASetUserDataB")) return err;
    s->A.reset(SUNSparseMatrix(n, n, adjoint.nnz(), CSC_MAT, c));
    s->ls.reset(SUNLinSol_KLU(s->yB.get(), s->A.get(), c));
    if (!s->A || !s->ls) return "creating the backward sparse matrix / KLU solver failed";
    if (!check(IDASetLinearSolverB(mem, s->which, s->ls.get(), s->A.get()), "IDASetLinearSolverB"))
      return err;
    if (!check(IDASetJacFnB(mem, s->which, &Impl::Jacobian), "IDASetJacFnB")) return err;
    // Differential parts in the error test: a_v always (it carries the position-level adjoint
    // constraint G a_v = g_lambda); a_q for GGL (G a_q = 0 is index 2 as well) but not for index
    // 3, where a_q is one level up, like the forward velocities.
    auto id = dae::AsEigen(s->idB.get());
    id.setZero();
    const bool aq_in_test = adjoint.ggl() || fo.scale_weights_by_step;
    if (aq_in_test) id.segment(0, nq).setOnes();
    id.segment(nq, nq).setOnes();
    if (!check(IDASetIdB(mem, s->which, s->idB.get()), "IDASetIdB")) return err;
    if (!check(IDASetSuppressAlgB(mem, s->which, SUNTRUE), "IDASetSuppressAlgB")) return err;
    IDASetMaxOrdB(mem, s->which, fo.max_order);
    dae::AsEigen(s->qB.get()).setZero();
    if (!s->gauss()) {
      if (!check(IDAQuadInitB(mem, s->which, &Impl::QuadratureRhs, s->qB.get()), "IDAQuadInitB"))
        return err;
      s->quad_size = nquad;
    }
  } else {
    dae::AsEigen(s->yB.get()) = start.a;
    dae::AsEigen(s->ypB.get()) = start.a_dot;
    if (!check(IDAReInitB(mem, s->which, t_end, s->yB.get(), s->ypB.get()), "IDAReInitB"))
      return err;
    const int wanted = s->gauss() ? -1 : nquad;
    if (s->quad_size != wanted) {
      // The segment spans a different number of control pieces than last time: a quadrature of
      // the new size (IDAQuadInitB again after freeing the old one), or none (Gauss).
      if (s->quad_size > 0) IDAQuadFree(IDAGetAdjIDABmem(mem, s->which));
      s->quad_size = -1;
      s->qB = dae::MakeNVector(nquad, forward->sun_context());
      dae::AsEigen(s->qB.get()).setZero();
      if (wanted > 0) {
        if (!check(IDAQuadInitB(mem, s->which, &Impl::QuadratureRhs, s->qB.get()),
                   "IDAQuadInitB"))
          return err;
        s->quad_size = nquad;
      }
    }
    dae::AsEigen(s->qB.get()).setZero();
    if (s->quad_size > 0 &&
        !check(IDAQuadReInitB(mem, s->which, s->qB.get()), "IDAQuadReInitB"))
      return err;
  }
  auto at = dae::AsEigen(s->atolB.get());
  at.segment(0, nq).setConstant(atol * (adjoint.ggl() ? 1.0 : fo.velocity_atol_factor));
  at.segment(nq, nq).setConstant(atol);
  at.segment(2 * nq, n - 2 * nq).setConstant(atol * fo.multiplier_atol_factor);
  this->rtol = rtol;
  horizon = param.tf() - param.t0();
  if (!check(IDAWFtolerances(IDAGetAdjIDABmem(mem, s->which), &Impl::ErrorWeights),
             "IDAWFtolerances (backward)"))
    return err;
  // First step. GGL: the forward's step at the segment end, the time scale of the solution
  // there (IDAS's own estimate from |a'| alone takes ~10 % more steps). Index 3: IDAS's
  // estimate; the forward's step was too large for a backward start at order 1 in 3 of 6
  // PD-2b runs (error-test failures down to hmin at the first node).
  double h_forward = 0.0;
  IDAGetLastStep(mem, &h_forward);
  const double length = t_end - forward->segment_begin(s->k);
  double h_last = std::abs(h_forward);
  if (!(h_last > 0.0)) h_last = 1e-3 * length;
  h_last = std::clamp(h_last, 1e-10 * length, 0.01 * length);
  const bool prefer_forward_step = adjoint.ggl();
  double h0 = 0.0;
  if (attempt == 0) h0 = prefer_forward_step ? h_last : 0.0;
  if (attempt == 1) h0 = prefer_forward_step ? 0.0 : h_last;
  if (attempt >= 2) h0 = 1e-3 * h_last;
  IDASetInitStepB(mem, s->which, -h0);  // backward: towards smaller t; 0: IDAS's estimate
  // The step-scaled weights need a step before the first one: a small one when IDAS chooses.
  s->h0 = h0 > 0.0 ? h0 : 1e-8 * horizon;
  IDASetMaxNumStepsB(mem, s->which, fo.max_steps);
  if (s->quad_size > 0) {
    IDASetQuadErrConB(mem, s->which, options.quadrature_error_control ? SUNTRUE : SUNFALSE);
    if (!check(IDAQuadSStolerancesB(mem, s->which, rtol, atol), "IDAQuadSStolerancesB"))
      return err;
  }
  return "";
}

// ---- AdjointSolver ---------------------------------------------------------------------------

AdjointSolver::AdjointSolver(dae::ForwardIntegrator* forward, const CostFunctional& cost,
                             const ControlParameterization& parameterization,
                             const AdjointOptions& options)
    : impl_(std::make_unique<Impl>(forward, cost, parameterization, options)) {
  if (parameterization.nu() != forward->model().nu())
    throw common::InputError("control", "parameterisation has " +
                                         std::to_string(parameterization.nu()) +
                                         " inputs, the model " +
                                         std::to_string(forward->model().nu()));
}

AdjointSolver::~AdjointSolver() = default;
const AdjointOptions& AdjointSolver::options() const { return impl_->options; }
void AdjointSolver::set_options(const AdjointOptions& options) { impl_->options = options; }
void AdjointSolver::set_deadline(std::chrono::steady_clock::time_point deadline) {
  impl_->deadline.Set(deadline);
}
AdjointDae& AdjointSolver::dae() { return impl_->adjoint; }

namespace {

// integral g_u phi_k dt for the weighted-square control terms, g_u = W (u - u_target):
// W ((G c)_k - u_target (G 1)_k) per input.
Eigen::VectorXd ControlTermsGradient(const CostFunctional& cost,
                                     const ControlParameterization& p, const Eigen::VectorXd& c) {
  const int nu = p.nu(), nb = p.num_basis();
  Eigen::VectorXd out = Eigen::VectorXd::Zero(p.num_parameters());
  const Eigen::VectorXd gc = p.ApplyGram(c);
  const Eigen::VectorXd g1 = p.ApplyGram(Eigen::VectorXd::Ones(p.num_parameters()));
  for (const RunningTerm& t : cost.running_terms()) {
    if (t.variable != Variable::kControl) continue;
    for (size_t i = 0; i < t.indices.size(); ++i) {
      const int j = t.indices[i];
      const double target = t.targets.size() ? t.targets[i] : 0.0;
      for (int k = 0; k < nb; ++k)
        out[p.index(k, j)] += t.weights[i] * (gc[p.index(k, j)] - target * g1[p.index(k, j)]);
    }
  }
  (void)nu;
  return out;
}

}  // namespace

namespace {

// 4-point Gauss-Legendre on [-1, 1]: exact for degree 7.
constexpr double kGaussX[4] = {-0.8611363115940526, -0.3399810435848563, 0.3399810435848563,
                               0.8611363115940526};
constexpr double kGaussW[4] = {0.3478548451374538, 0.6521451548625461, 0.6521451548625461,
                               0.3478548451374538};

}  // namespace

AdjointResult AdjointSolver::Solve(const ParameterizedControl& u, Eigen::VectorXd* gradient,
                                   const std::vector<double>& output_times,
                                   AdjointTrajectory* trajectory) {
  Impl& m = *impl_;
  AdjointResult result;
  m.control = &u;
  m.cache_valid = false;
  m.callback_error.clear();
  dae::ForwardIntegrator& fwd = *m.forward;
  const int nseg = fwd.num_segments();
  const int nq = m.adjoint.nq(), nu = m.param.nu(), n = m.adjoint.size();
  *gradient = ControlTermsGradient(m.cost, m.param, u.coefficients());
  m.deadline.Reset();
  auto fwd_segment_time = [&](int k) { return k < nseg ? fwd.segment_end(k) : 0.0; };
  auto fail = [&](int k, const std::string& what) {
    result.ok = false;
    // The deadline, seen here or by the forward integrator's re-integration between checkpoints.
    if (m.deadline.hit() || m.deadline.Passed()) {
      result.time_limit = true;
      result.message = "time limit reached during the backward solve at t = " +
                       Num(m.deadline.hit() ? m.deadline.t() : fwd_segment_time(k)) + " (segment " +
                       std::to_string(k + 1) + " of " + std::to_string(nseg) + ")";
      return result;
    }
    result.message = "adjoint integration failed in segment " + std::to_string(k + 1) + " of " +
                     std::to_string(nseg) + ": " + what;
    if (!m.callback_error.empty()) result.message += " (" + m.callback_error + ")";
    return result;
  };
  if (nseg < 1) return fail(0, "no recorded forward solution");

  const double t0 = fwd.segment_begin(0), tf = fwd.segment_end(nseg - 1);
  const double eps = 1e-12 * std::max({1.0, std::abs(t0), std::abs(tf)});
  int pieces = 0;
  for (int k = 0; k < nseg; ++k) {
    if (fwd.segment_breakpoints(k).empty()) {
      ++pieces;
      continue;
    }
    pieces += 1 + static_cast<int>(fwd.segment_breakpoints(k).size());
    // Index 3: a_q jumps where lambda' does, i.e. where du/dt does; the cubic spline is C2.
    if (!m.adjoint.ggl() && m.param.kind() != ControlKind::kCubicSpline)
      return fail(k, "index 3 needs a restart at every control node "
                     "(IntegratorOptions::restart_at_continuous_breakpoints): its adjoint jumps "
                     "there (a_q, with lambda')");
  }
  if (m.param.intervals() != pieces || std::abs(m.param.t0() - t0) > eps ||
      std::abs(m.param.tf() - tf) > eps)
    return fail(0, "the forward solution has " + std::to_string(pieces) +
                       " control pieces on [" + Num(t0) + ", " + Num(tf) +
                       "], the parameterisation " + std::to_string(m.param.intervals()) +
                       " intervals on [" + Num(m.param.t0()) + ", " + Num(m.param.tf()) + "]");

  const int nt = static_cast<int>(output_times.size());
  if (trajectory) {
    trajectory->t = output_times;
    trajectory->a.setConstant(n, nt, NAN);
    trajectory->stationarity.setConstant(nu, nt, NAN);
  }
  auto record = [&](int col, const Eigen::VectorXd& a, double t, int cseg) {
    Eigen::VectorXd uu, gu;
    u.Eval(t, cseg, &uu, nullptr);
    const Eigen::VectorXd z = Eigen::VectorXd::Zero(nq);
    m.cost.RunningGradient(z, z, Eigen::VectorXd::Zero(m.adjoint.nlambda()), uu, nullptr,
                           nullptr, nullptr, &gu);
    trajectory->a.col(col) = a;
    trajectory->stationarity.col(col) =
        gu - m.adjoint.model().input_matrix().transpose() * a.segment(nq, nq);
  };
  int next_out = nt - 1;  // outputs are visited backward

  while (static_cast<int>(m.segments.size()) < nseg) {
    auto s = std::make_unique<Impl::Segment>();
    s->owner = &m;
    s->k = static_cast<int>(m.segments.size());
    m.segments.push_back(std::move(s));
  }

  Eigen::VectorXd a_plus;
  double scale = 1.0;
  ProjectedAdjoint start;
  for (int k = nseg - 1; k >= 0; --k) {
    Impl::Segment* s = m.segments[k].get();
    const double tb = fwd.segment_begin(k), te = fwd.segment_end(k);
    s->first_piece = fwd.segment_first_control_piece(k);
    s->breakpoints = fwd.segment_breakpoints(k);
    s->first_basis = m.param.first_basis(s->first_piece);
    s->nquad = (m.param.first_basis(s->last_piece()) + m.param.num_active() - s->first_basis) * nu;
    const dae::ConsistentState& xe = fwd.segment_end_state(k);
    ForwardPoint x;
    x.t = te;
    x.q = xe.q;
    x.v = xe.v;
    x.lambda = xe.lambda;
    u.Eval(te, s->last_piece(), &x.u, &x.u_dot);
    try {
      if (k == nseg - 1) {
        Eigen::VectorXd h_q, h_v;
        m.cost.TerminalGradient(x.q, x.v, &h_q, &h_v);
        m.projector.Terminal(x, h_q, h_v, m.options.terminal, &start);
        scale = std::max(1.0, start.a.segment(0, 2 * nq).lpNorm<Eigen::Infinity>());
      } else {
        m.projector.Breakpoint(x, a_plus, m.options.breakpoints, &start);
      }
    } catch (const std::exception& e) {
      return fail(k, std::string("projection of the adjoint: ") + e.what());
    }
    if (!start.a.allFinite()) return fail(k, "the projected adjoint is not finite");
    result.max_projection_residual =
        std::max({result.max_projection_residual, start.position_residual,
                  start.velocity_residual});

    m.cache_valid = false;  // the projection moved the AdjointDae's forward point
    // Up to three attempts with different first steps (Prepare): IDAS's first backward step
    // after a restart is the fragile one (index 3 especially).
    const int first_out = next_out;
    std::string what;
    void* mem = nullptr;
    // The gradient integral step by step (AdjointSolver header, 3): after every backward step
    // [tn, t_prev], 4-point Gauss-Legendre on its parts between control nodes, a_v from the
    // step's interpolation polynomial (IDAGetDky), so that the integrand -B^T a_v phi_k is
    // smooth on every part and the rule as accurate as IDAS's dense output. IDAS's quadrature
    // (not error-controlled, see AdjointOptions) integrated it with the adjoint's steps, which
    // across continuous nodes straddle the kinks of phi_k (PD-2b, swing, merged segments:
    // 1.7e-3 of max |dJ/dc|), and from a zero start at order 1 at every restart (3.7e-6 with
    // restarts). Against rtol 1e-11: 4.5e-8 either way.
    Eigen::VectorXd gauss_sum(s->gauss() ? s->nquad : 0);
    auto gauss_step = [&](void* bmem, double lo, double hi) {
      // The parts of [lo, hi] between the segment's continuous breakpoints.
      const auto& bps = s->breakpoints;
      double upper = hi;
      while (upper > lo) {
        const auto it = std::lower_bound(bps.begin(), bps.end(), upper);  // first >= upper
        double lower = lo;
        if (it != bps.begin() && *(it - 1) > lo) lower = *(it - 1);
        const double mid = 0.5 * (lower + upper), half = 0.5 * (upper - lower);
        const int piece = s->PieceAt(mid);
        const int local = m.param.first_basis(piece) - s->first_basis;
        for (int i = 0; i < 4; ++i) {
          const double t = mid + half * kGaussX[i];
          IDAGetDky(bmem, t, 0, s->dky.get());
          const Eigen::Map<const Eigen::VectorXd> a_v(N_VGetArrayPointer(s->dky.get()) + nq, nq);
          m.quad_r.noalias() = -(m.adjoint.model().input_matrix().transpose() * a_v);
          double phi[kMaxActiveBasis];
          m.param.BasisValues(t, piece, phi);
          for (int j = 0; j < m.param.num_active(); ++j)
            gauss_sum.segment((local + j) * nu, nu) += (half * kGaussW[i] * phi[j]) * m.quad_r;
        }
        upper = lower;
      }
    };
    for (int attempt = 0; attempt < kAttempts; ++attempt) {
      next_out = first_out;
      gauss_sum.setZero();
      const std::string err = m.Prepare(s, start, te, scale, attempt);
      if (!err.empty()) return fail(k, err);
      mem = s->mem;
      Impl::current = s;
      s->log.Clear();
      what.clear();
      ++result.attempts;

      // Outputs on this segment, latest first: (tb, te), plus te on the last segment and tb
      // (the right limit) on every segment.
      auto output_in_segment = [&](double t) {
        return t >= tb - eps && !(k < nseg - 1 && t >= te - eps);
      };
      for (; trajectory && next_out >= 0; --next_out) {
        const double t = output_times[next_out];
        if (!output_in_segment(t) || t < te - eps) break;
        record(next_out, start.a, te, s->last_piece());
      }
      if (s->gauss()) {
        // One backward step at a time (the same steps as IDA_NORMAL); IDASolveB stops exactly
        // at tb, the first checkpoint of the segment's forward memory.
        void* bmem = IDAGetAdjIDABmem(mem, s->which);
        double t_prev = te;
        while (t_prev > tb + eps) {
          if (m.deadline.PassedAt(t_prev)) {
            what = "deadline";
            break;
          }
          const int flag = IDASolveB(mem, tb, IDA_ONE_STEP);
          if (flag < 0) {
            what = std::string("IDASolveB returned ") + dae::IdaFlagName(flag);
            break;
          }
          double tn = t_prev;
          IDAGetCurrentTime(bmem, &tn);
          if (tn < tb) tn = tb;
          gauss_step(bmem, tn, t_prev);
          for (; trajectory && next_out >= 0; --next_out) {
            const double t = output_times[next_out];
            if (!output_in_segment(t) || t <= tb + eps || t < tn) break;
            IDAGetDky(bmem, t, 0, s->dky.get());
            record(next_out, dae::AsEigen(s->dky.get()), t, s->PieceAt(t));
          }
          t_prev = tn;
        }
      } else {
        for (; trajectory && next_out >= 0; --next_out) {
          const double t = output_times[next_out];
          if (!output_in_segment(t) || t <= tb + eps) break;  // tb: after the segment's solve
          const int flag = IDASolveB(mem, t, IDA_NORMAL);
          if (flag < 0) {
            what = std::string("IDASolveB to an output time returned ") + dae::IdaFlagName(flag);
            break;
          }
          double tret = 0.0;
          if (IDAGetB(mem, s->which, &tret, s->yB.get(), s->ypB.get()) < 0)
            return fail(k, "IDAGetB");
          record(next_out, dae::AsEigen(s->yB.get()), t, s->PieceAt(t));
        }
        if (what.empty()) {
          const int flag = IDASolveB(mem, tb, IDA_NORMAL);
          if (flag < 0) what = std::string("IDASolveB returned ") + dae::IdaFlagName(flag);
        }
      }
      Impl::current = nullptr;
      if (what.empty() || m.deadline.hit()) break;
      if (!s->log.last().empty()) what += ": " + s->log.last();
    }
    if (!what.empty()) return fail(k, what);
    double tret = 0.0;
    if (IDAGetB(mem, s->which, &tret, s->yB.get(), s->ypB.get()) < 0) return fail(k, "IDAGetB");
    a_plus = dae::AsEigen(s->yB.get());
    if (s->gauss()) {
      gradient->segment(m.param.index(s->first_basis, 0), s->nquad) += gauss_sum;
    } else {
      if (IDAGetQuadB(mem, s->which, &tret, s->qB.get()) < 0) return fail(k, "IDAGetQuadB");
      gradient->segment(m.param.index(s->first_basis, 0), s->nquad) += dae::AsEigen(s->qB.get());
    }

    for (; trajectory && next_out >= 0; --next_out) {
      const double t = output_times[next_out];
      if (t < tb - eps) break;
      record(next_out, a_plus, tb, s->first_piece);
    }

    void* bmem = IDAGetAdjIDABmem(mem, s->which);
    if (bmem) {
      dae::IntegratorStats st;
      IDAGetNumSteps(bmem, &st.steps);
      IDAGetNumResEvals(bmem, &st.residual_evals);
      IDAGetNumJacEvals(bmem, &st.jacobian_evals);
      IDAGetNumLinSolvSetups(bmem, &st.factorizations);
      IDAGetNumNonlinSolvIters(bmem, &st.nonlinear_iters);
      IDAGetNumErrTestFails(bmem, &st.error_test_fails);
      IDAGetNumNonlinSolvConvFails(bmem, &st.nonlinear_conv_fails);
      result.stats.Add(st);
    }
  }
  return result;
}

}  // namespace ocp
