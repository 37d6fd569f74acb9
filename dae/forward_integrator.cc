#include "dae/forward_integrator.h"

#include <idas/idas.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <exception>
#include <limits>

#include "dae/augmented_solver.h"
#include "dae/consistent_state.h"
#include "common/format_number.h"
#include "common/deadline.h"
#include "dae/idas_util.h"
#include "dae/klu_adapter.h"
#include "common/input_error.h"
#include "dae/newton_matrix.h"

namespace dae {
namespace {

// IntegratorOptions::mu_weights_from_positions: mu's weight 1 / (c rtol |q|_inf + atol_mu).
// A larger c costs steps and multiplier accuracy, a much smaller one brings back CH-64's
// convergence failure; 0.01 passes CH-2..64 and the accuracy tests (docs/benchmarks.md §11).
constexpr double kMuPositionScale = 0.01;


}  // namespace

struct ForwardIntegrator::Impl {
  Impl(const DescriptorModel& m, const IntegratorOptions& o) : model(m), options(o) {}

  // One IDAS problem per segment, created on first use and re-initialised (IDAReInit) on later
  // calls, so that each keeps its own adjoint checkpoints.
  struct Segment {
    Impl* owner = nullptr;
    IdaMemoryPtr mem;
    NVectorPtr y, yp, id, atol, yq;
    SunMatrixPtr a;
    SunLinearSolverPtr ls;
    IdaErrorLog log;
    int num_quadratures = -1;  // -1: no IDAQuadInit yet
    bool adjoint_initialized = false;
    bool recording = false;  // the last Solve recorded this segment for the adjoint
    double t_begin = 0.0, t_end = 0.0;
    double h0 = 0.0;  // initial step of the current run
    double t_reached = 0.0;  // where IDAS returned last in the current run
    // Control piece (ControlFunction::Eval's segment) at t_begin; on a segment with stops,
    // first_piece on [t_begin, stops[0]), first_piece + j after stops[j - 1] (PieceAt).
    int control_segment = 0;
    int first_piece = 0;
    std::vector<double> stops;  // continuous breakpoints crossed without a restart
    // The control piece at t for the callbacks: with continuous breakpoints inside the segment,
    // from t itself (the right piece at a breakpoint; u is continuous there). Steps may
    // straddle those breakpoints, and IDAS re-integrates the forward problem between adjoint
    // checkpoints long after the forward pass.
    int PieceAt(double t) const {
      if (stops.empty()) return control_segment;
      return first_piece +
             static_cast<int>(std::upper_bound(stops.begin(), stops.end(), t) - stops.begin());
    }
    ConsistentState begin_state, end_state;
  };

  const DescriptorModel& model;
  IntegratorOptions options;
  int nq = 0, nl = 0, nu = 0, n = 0;
  bool ggl = false;
  SunContext ctx;
  ModelData data;
  JacobianBlocks blocks;
  std::unique_ptr<ForwardNewtonMatrix> newton;
  std::unique_ptr<AugmentedSolver> augmented;  // restarts and rate estimates
  // Valid during Solve and, with record_for_adjoint, for the backward pass after it (IDAS
  // re-integrates the forward problem between checkpoints).
  const ControlFunction* control = nullptr;
  const QuadratureIntegrand* quadrature = nullptr;
  std::vector<std::unique_ptr<Segment>> segments;
  int num_segments = 0;
  double horizon = 1.0;        // tf - t0 of the last Solve: the time scale of the weight scaling
  std::string callback_error;  // an exception or pattern violation inside a callback
  common::Deadline deadline;  // hit(): the residual refused because it passed, at deadline.t()
  Eigen::VectorXd u, mu, quad_out;
  std::vector<double> quad_start;  // the integrals up to the begin of the segment being set up
  Eigen::VectorXd jq, jv, jl, qq, qv, ql;  // Jacobian / quadrature workspaces
  Eigen::VectorXd sample_lambda;
  Eigen::VectorXd sample_q, sample_v, sample_l;  // the state at an output time

  // The segments of one Solve: segment k is [bounds[k], bounds[k + 1]], crossing the
  // continuous breakpoints stops[k] without a restart.
  struct SegmentPlan {
    std::vector<double> bounds;
    std::vector<std::vector<double>> stops;
    std::vector<double> breakpoints;  // all of u's
    double eps = 0.0;                 // time tolerance of the horizon
    int size() const { return static_cast<int>(bounds.size()) - 1; }
    // The control piece at t: the number of breakpoints <= t (the right piece at a breakpoint).
    int PieceAt(double t) const {
      return static_cast<int>(std::upper_bound(breakpoints.begin(), breakpoints.end(), t + eps) -
                              breakpoints.begin());
    }
  };
  struct SegmentError {  // where and why a segment's integration failed
    double t = 0.0;
    std::string what;
  };

  // The phases of Solve, in order.
  void CheckSolveInputs(const ConsistentState& x0, double tf, const ControlFunction& u,
                        const std::vector<double>& output_times,
                        const QuadratureIntegrand* quadrature) const;
  SegmentPlan SplitSegments(const ControlFunction& u, double t0, double tf) const;
  void BeginSolve(const ControlFunction& u, const QuadratureIntegrand* integrand, double t0,
                  double tf, const std::vector<double>& output_times, Trajectory* out);
  Segment* StartSegment(const SegmentPlan& plan, int k, bool record,
                        const std::vector<double>& integrals, ConsistentState* state,
                        std::string* error);
  void RestartAtBreakpoint(const Segment& s, ConsistentState* state);
  bool IntegrateSegment(Segment* s, bool last, double eps, bool record,
                        const std::vector<double>& output_times, int* next_out, Trajectory* out,
                        SegmentError* error);
  int Advance(Segment* s, double tout, bool record);
  bool AccumulateQuadratures(Segment* s, Trajectory* out, SegmentError* error);
  SegmentError IdaFailure(const Segment& s, int flag, const char* call) const;
  IntegrationResult Failure(const SegmentPlan& plan, int k, double t, const std::string& what) const;

  Segment* GetSegment(int k, std::string* error);
  std::string InitSegment(Segment* s, const ConsistentState& x0, bool record);
  std::string CreateIdaProblem(Segment* s, double t0);
  std::string InitQuadrature(Segment* s);
  std::string InitRecording(Segment* s);
  void EstimateRates(const Segment& s, const ConsistentState& x, Eigen::VectorXd* a_dot,
                     Eigen::VectorXd* lambda_dot);
  double InitialStep(const Segment& s, const ConsistentState& x,
                     const Eigen::VectorXd& a_dot) const;
  void Unpack(N_Vector y, Eigen::VectorXd* q, Eigen::VectorXd* v, Eigen::VectorXd* lambda) const;
  void Sample(const Segment& s, double t, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
              const Eigen::VectorXd& lambda, int col, Trajectory* out);
  bool VelocitiesInErrorTest() const {
    using V = IntegratorOptions::VelocityErrorTest;
    if (options.velocity_error_test == V::kInclude) return true;
    if (options.velocity_error_test == V::kExclude) return false;
    return ggl || options.scale_weights_by_step;
  }

  static int Residual(double t, N_Vector yy, N_Vector yp, N_Vector rr, void* user_data);
  static int Jacobian(double t, double c_j, N_Vector yy, N_Vector yp, N_Vector rr, SUNMatrix J,
                      void* user_data, N_Vector, N_Vector, N_Vector);
  // IDAS error weights (IDAWFtolerances), called before every step; see
  // IntegratorOptions::scale_weights_by_step.
  static int ErrorWeights(N_Vector y, N_Vector ewt, void* user_data) {
    auto* s = static_cast<Segment*>(user_data);
    const Impl& m = *s->owner;
    const auto yy = AsEigen(y), at = AsEigen(s->atol.get());
    auto w = AsEigen(ewt);
    w = 1.0 / (m.options.rtol * yy.array().abs() + at.array());
    if (m.options.mu_weights_from_positions && m.ggl && m.nl > 0) {
      // See IntegratorOptions::mu_weights_from_positions.
      const double sq =
          kMuPositionScale * m.options.rtol * yy.segment(0, m.nq).lpNorm<Eigen::Infinity>();
      w.segment(2 * m.nq + m.nl, m.nl) = 1.0 / (sq + at.segment(2 * m.nq + m.nl, m.nl).array());
    }
    if (m.options.scale_weights_by_step) {
      // Before the first step IDAS's current step is stale (0, or the last call's): use h0.
      long steps = 0;
      IDAGetNumSteps(s->mem.get(), &steps);
      double h = s->h0;
      if (steps > 0) IDAGetCurrentStep(s->mem.get(), &h);
      const double r = std::min(1.0, std::abs(h) / m.horizon);
      if (m.ggl) {
        w.segment(2 * m.nq, 2 * m.nl) *= r;
      } else {
        w.segment(m.nq, m.nq) *= r;
        w.segment(2 * m.nq, m.nl) *= r * r;
      }
    }
    return 0;
  }
  static int QuadratureRhs(double t, N_Vector yy, N_Vector yp, N_Vector rq, void* user_data);
};

// ---- callbacks (no exception may cross the C frames of IDAS) --------------------------------

int ForwardIntegrator::Impl::Residual(double t, N_Vector yy, N_Vector yp, N_Vector rr,
                                      void* user_data) {
  auto* s = static_cast<Impl::Segment*>(user_data);
  Impl& m = *s->owner;
  if (m.deadline.PassedAt(t)) {
    m.callback_error = "time limit reached during the forward solve at t = " + common::FormatShort(t);
    return -1;
  }
  try {
    m.control->Eval(t, s->PieceAt(t), &m.u, nullptr);
    ForwardResidual(m.model, m.ggl, AsEigen(yy), AsEigen(yp), m.u, &m.data, AsEigen(rr));
    // Non-finite values come from the model or the control, not from a too-large step (a
    // recoverable return would let IDAS creep towards the bad time with ever smaller steps).
    if (AsEigen(rr).allFinite()) return 0;
    m.callback_error = "the residual is not finite at t = " + common::FormatShort(t) + " (control u = " +
                       common::FormatShort(m.u.size() ? m.u[0] : 0.0) + (m.u.size() > 1 ? ", ..." : "") + ")";
    return -1;
  } catch (const std::exception& e) {
    m.callback_error = std::string("residual at t = ") + common::FormatShort(t) + ": " + e.what();
    return -1;
  }
}

int ForwardIntegrator::Impl::Jacobian(double t, double c_j, N_Vector yy, N_Vector, N_Vector,
                                      SUNMatrix J, void* user_data, N_Vector, N_Vector, N_Vector) {
  auto* s = static_cast<Impl::Segment*>(user_data);
  Impl& m = *s->owner;
  try {
    const double* y = N_VGetArrayPointer(yy);
    const int nq = m.nq, nl = m.nl;
    // Copies into the workspace vectors (same sizes every call: no allocation).
    m.jq = Eigen::Map<const Eigen::VectorXd>(y, nq);
    m.jv = Eigen::Map<const Eigen::VectorXd>(y + nq, nq);
    m.jl = Eigen::Map<const Eigen::VectorXd>(y + 2 * nq, nl);
    if (m.ggl) m.mu = Eigen::Map<const Eigen::VectorXd>(y + 2 * nq + nl, nl);
    m.control->Eval(t, s->PieceAt(t), &m.u, nullptr);
    FillJacobianBlocks(m.model, m.jq, m.jv, m.jl, m.u, m.ggl ? &m.mu : nullptr, &m.data,
                       &m.blocks);
    std::string error;
    if (!m.newton->Fill(c_j, J, &error)) {
      m.callback_error = error;
      return -1;
    }
    // The factorization of J: while recording, a fresh one at every update (klu_adapter.h);
    // otherwise SUNDIALS' refactorization, which rounds the index-3 multipliers differently
    // (forward_arm_test).
    return 0;
  } catch (const std::exception& e) {
    m.callback_error = std::string("Jacobian at t = ") + common::FormatShort(t) + ": " + e.what();
    return -1;
  }
}

int ForwardIntegrator::Impl::QuadratureRhs(double t, N_Vector yy, N_Vector, N_Vector rq,
                                           void* user_data) {
  auto* s = static_cast<Impl::Segment*>(user_data);
  Impl& m = *s->owner;
  try {
    const double* y = N_VGetArrayPointer(yy);
    const int nq = m.nq, nl = m.nl;
    m.qq = Eigen::Map<const Eigen::VectorXd>(y, nq);
    m.qv = Eigen::Map<const Eigen::VectorXd>(y + nq, nq);
    m.ql = Eigen::Map<const Eigen::VectorXd>(y + 2 * nq, nl);
    m.control->Eval(t, s->PieceAt(t), &m.u, nullptr);
    m.quadrature->Eval(t, m.qq, m.qv, m.ql, m.u, &m.quad_out);
    if (m.quad_out.size() != N_VGetLength(rq)) {
      m.callback_error = "quadrature integrand returned " + std::to_string(m.quad_out.size()) +
                         " values, size() says " + std::to_string(N_VGetLength(rq));
      return -1;
    }
    AsEigen(rq) = m.quad_out;
    if (m.quad_out.allFinite()) return 0;
    m.callback_error = "the quadrature integrand is not finite at t = " + common::FormatShort(t);
    return -1;
  } catch (const std::exception& e) {
    m.callback_error = std::string("quadrature at t = ") + common::FormatShort(t) + ": " + e.what();
    return -1;
  }
}

// ---- segments --------------------------------------------------------------------------------

ForwardIntegrator::Impl::Segment* ForwardIntegrator::Impl::GetSegment(int k, std::string* error) {
  while (static_cast<int>(segments.size()) <= k) {
    auto s = std::make_unique<Segment>();
    s->owner = this;
    SUNContext c = ctx.get();
    s->y = MakeNVector(n, c);
    s->yp = MakeNVector(n, c);
    s->id = MakeNVector(n, c);
    s->atol = MakeNVector(n, c);
    s->mem.reset(IDACreate(c));
    if (!s->mem) {
      *error = "IDACreate failed";
      return nullptr;
    }
    segments.push_back(std::move(s));
  }
  return segments[k].get();
}

// (Re)starts segment s's IDAS problem at the consistent state x0: y = [q, v, lambda, mu = 0],
// y' = [v, a, lambda', 0] (lambda', which does not enter the residual, only IDAS's predictor,
// and a' from a difference of the augmented system), the first step, the stop time, the
// quadrature and, with record, the adjoint checkpoints.
std::string ForwardIntegrator::Impl::InitSegment(Segment* s, const ConsistentState& x0,
                                                 bool record) {
  s->recording = record;
  void* mem = s->mem.get();
  Eigen::VectorXd a_dot, lambda_dot;
  EstimateRates(*s, x0, &a_dot, &lambda_dot);
  auto y = AsEigen(s->y.get()), yp = AsEigen(s->yp.get());
  y.setZero();
  yp.setZero();
  y.segment(0, nq) = x0.q;
  y.segment(nq, nq) = x0.v;
  y.segment(2 * nq, nl) = x0.lambda;
  yp.segment(0, nq) = x0.v;
  yp.segment(nq, nq) = x0.a;
  yp.segment(2 * nq, nl) = lambda_dot;

  std::string err;
  if (!s->ls) {
    if (!(err = CreateIdaProblem(s, x0.t)).empty()) return err;
  } else if (!(err = IdaCheck(IDAReInit(mem, x0.t, s->y.get(), s->yp.get()), "IDAReInit",
                              &s->log))
                  .empty()) {
    return err;
  }
  // A fresh factorization at every setup only while recording (klu_adapter.h says why).
  SetKluFreshFactorization(s->ls.get(), record);
  s->h0 = options.initial_step > 0.0 ? options.initial_step : InitialStep(*s, x0, a_dot);
  IDASetInitStep(mem, s->h0);
  IDASetStopTime(mem, s->t_end);
  if (!(err = InitQuadrature(s)).empty()) return err;
  if (record) return InitRecording(s);
  return "";
}

// The first use of a segment's IDAS memory: IDAInit at y, y', the error-test set and weights,
// the sparse Newton matrix with KLU.
std::string ForwardIntegrator::Impl::CreateIdaProblem(Segment* s, double t0) {
  void* mem = s->mem.get();
  std::string err;
  s->log.Attach(mem);
  if (!(err = IdaCheck(IDAInit(mem, &Impl::Residual, t0, s->y.get(), s->yp.get()), "IDAInit",
                       &s->log))
           .empty())
    return err;
  // Differential (1) or algebraic (0); algebraic parts are left out of the error test.
  auto id = AsEigen(s->id.get());
  id.setZero();
  id.segment(0, nq).setOnes();
  if (VelocitiesInErrorTest()) id.segment(nq, nq).setOnes();
  auto atol = AsEigen(s->atol.get());
  atol.segment(0, nq).setConstant(options.atol);
  atol.segment(nq, nq).setConstant(options.atol * options.velocity_atol_factor);
  atol.segment(2 * nq, n - 2 * nq).setConstant(options.atol * options.multiplier_atol_factor);
  // The weights are computed by ErrorWeights (atol vector, optional step scaling).
  if (!(err = IdaCheck(IDAWFtolerances(mem, &Impl::ErrorWeights), "IDAWFtolerances", &s->log))
           .empty())
    return err;
  IDASetUserData(mem, s);
  IDASetId(mem, s->id.get());
  IDASetSuppressAlg(mem, SUNTRUE);
  IDASetMaxOrd(mem, options.max_order);
  s->a.reset(SUNSparseMatrix(n, n, newton->nnz(), CSC_MAT, ctx.get()));
  s->ls.reset(SUNLinSol_KLU(s->y.get(), s->a.get(), ctx.get()));
  if (!s->a || !s->ls) return "creating the sparse matrix / KLU solver failed";
  if (!(err = IdaCheck(IDASetLinearSolver(mem, s->ls.get(), s->a.get()), "IDASetLinearSolver",
                       &s->log))
           .empty())
    return err;
  IDASetJacFn(mem, &Impl::Jacobian);
  return "";
}

// The quadrature of the segment (none without an integrand), started from 0 or, with
// IntegratorOptions::quadrature_across_segments, from its value at the segment's begin
// (quad_start).
std::string ForwardIntegrator::Impl::InitQuadrature(Segment* s) {
  void* mem = s->mem.get();
  const int nquad = quadrature ? quadrature->size() : 0;
  if (nquad == 0) {
    if (s->num_quadratures > 0) {
      IDAQuadFree(mem);
      s->num_quadratures = -1;
    }
    return "";
  }
  std::string err;
  const bool create = s->num_quadratures != nquad;
  if (create) {
    if (s->num_quadratures > 0) IDAQuadFree(mem);
    s->yq = MakeNVector(nquad, ctx.get());
  }
  auto yq = AsEigen(s->yq.get());
  for (int i = 0; i < nquad; ++i)
    yq[i] = options.quadrature_across_segments && i < static_cast<int>(quad_start.size())
                ? quad_start[i]
                : 0.0;
  if (create) {
    if (!(err = IdaCheck(IDAQuadInit(mem, &Impl::QuadratureRhs, s->yq.get()), "IDAQuadInit",
                         &s->log))
             .empty())
      return err;
    s->num_quadratures = nquad;
  } else {
    if (!(err = IdaCheck(IDAQuadReInit(mem, s->yq.get()), "IDAQuadReInit", &s->log)).empty())
      return err;
  }
  IDASetQuadErrCon(mem, SUNTRUE);
  IDAQuadSStolerances(mem, options.rtol, options.atol);
  return "";
}

// The adjoint checkpoints of the segment (IDAAdjInit once, IDAAdjReInit after).
std::string ForwardIntegrator::Impl::InitRecording(Segment* s) {
  void* mem = s->mem.get();
  std::string err;
  if (!s->adjoint_initialized) {
    if (!(err = IdaCheck(IDAAdjInit(mem, options.checkpoint_steps, IDA_HERMITE), "IDAAdjInit",
                         &s->log))
             .empty())
      return err;
    s->adjoint_initialized = true;
  } else if (!(err = IdaCheck(IDAAdjReInit(mem), "IDAAdjReInit", &s->log)).empty()) {
    return err;
  }
  return "";
}

// a' and lambda' at a consistent state by a forward difference of the augmented system along the
// second-order Taylor path (q + d v + d^2/2 a, v + d a): error O(d), enough for a predictor and a
// step-size estimate.
void ForwardIntegrator::Impl::EstimateRates(const Segment& s, const ConsistentState& x,
                                            Eigen::VectorXd* a_dot, Eigen::VectorXd* lambda_dot) {
  const double d = 1e-6 * std::max(1e-3, s.t_end - s.t_begin);
  a_dot->setZero(nq);
  lambda_dot->setZero(nl);
  try {
    Eigen::VectorXd ud, a1, l1;
    control->Eval(x.t + d, s.control_segment, &ud, nullptr);
    const Eigen::VectorXd q1 = x.q + d * x.v + 0.5 * d * d * x.a, v1 = x.v + d * x.a;
    if (!augmented->Solve(q1, v1, ud, &l1, &a1)) return;  // singular: leave zeros
    *a_dot = (a1 - x.a) / d;
    *lambda_dot = (l1 - x.lambda) / d;
  } catch (const std::exception&) {
    // Leave zeros: IDAS copes, only less efficiently.
  }
}

// The first step of IDAS is backward Euler, local error ~ h^2/2 y''. IDAS's own estimate only
// bounds |h y'| and, for a system starting at rest, gives steps so small (1e-13) that the Newton
// matrix (conditioned like 1/h^2 for GGL, 1/h^3 for index 3) no longer yields converged
// multipliers. Estimate instead the step whose local error passes the test with margin.
double ForwardIntegrator::Impl::InitialStep(const Segment& s, const ConsistentState& x,
                                            const Eigen::VectorXd& a_dot) const {
  auto wrms = [&](const Eigen::VectorXd& e, const Eigen::VectorXd& ref, double atol) {
    const Eigen::ArrayXd w = options.rtol * ref.array().abs() + atol;
    return std::sqrt((e.array() / w).square().mean());
  };
  const double length = s.t_end - s.t_begin;
  double h = 0.01 * length;
  const double nq2 = wrms(x.a, x.q, options.atol);  // q'' = a
  if (nq2 > 0.0) h = std::min(h, 0.5 * std::sqrt(2.0 / nq2));
  if (VelocitiesInErrorTest()) {
    const double nv2 = wrms(a_dot, x.v, options.atol * options.velocity_atol_factor);
    // Index 3 with scaled weights tests h/T times the velocity error: h^3 |a'| / (2T) <= 1.
    const bool scaled = !ggl && options.scale_weights_by_step;
    if (nv2 > 0.0)
      h = std::min(h, scaled ? 0.5 * std::cbrt(2.0 * horizon / nv2) : 0.5 * std::sqrt(2.0 / nv2));
  }
  return h;
}

void ForwardIntegrator::Impl::Unpack(N_Vector yv, Eigen::VectorXd* q, Eigen::VectorXd* v,
                                     Eigen::VectorXd* lambda) const {
  auto y = AsEigen(yv);
  *q = y.segment(0, nq);
  *v = y.segment(nq, nq);
  *lambda = y.segment(2 * nq, nl);
}

void ForwardIntegrator::Impl::Sample(const Segment& s, double t, const Eigen::VectorXd& q,
                                     const Eigen::VectorXd& v, const Eigen::VectorXd& lambda,
                                     int col, Trajectory* out) {
  control->Eval(t, s.PieceAt(t), &u, nullptr);
  out->t[col] = t;
  out->u.col(col) = u;
  out->q.col(col) = q;
  out->v.col(col) = v;
  out->lambda.col(col) = lambda;
  // Across continuous breakpoints IDAS's lambda comes from a polynomial spanning the kink of
  // lambda' (MP-3a, PWL: 3.5e-6 of max |lambda| instead of < 1e-6): report the multipliers of
  // the augmented system at (q, v, u) there, as accurate as q and v.
  if (!s.stops.empty() && nl > 0 && augmented->Solve(q, v, u, &sample_lambda, nullptr))
    out->lambda.col(col) = sample_lambda;
  model.CalcDerivatives(q, v, lambda, u, &data);
  out->phi_norm[col] = nl ? data.phi.lpNorm<Eigen::Infinity>() : 0.0;
  out->phi_dot_norm[col] = nl ? (data.phi_q * v).lpNorm<Eigen::Infinity>() : 0.0;
}

// ---- ForwardIntegrator -----------------------------------------------------------------------

ForwardIntegrator::ForwardIntegrator(const DescriptorModel& model, const IntegratorOptions& options)
    : impl_(std::make_unique<Impl>(model, options)) {
  std::string error;
  if (!options.IsValid(&error)) throw common::InputError("integrator options", error);
  Impl& m = *impl_;
  m.nq = model.nq();
  m.nl = model.nlambda();
  m.nu = model.nu();
  m.ggl = options.formulation == Formulation::kGGL;
  m.n = 2 * m.nq + (m.ggl ? 2 : 1) * m.nl;
  m.data = model.CreateData();
  // The patterns are fixed by the model at Finalize; one evaluation fixes those of the blocks.
  m.mu = Eigen::VectorXd::Zero(m.nl);
  FillJacobianBlocks(model, model.InitialPositions(), model.InitialVelocities(),
                     Eigen::VectorXd::Zero(m.nl), Eigen::VectorXd::Zero(m.nu),
                     m.ggl ? &m.mu : nullptr, &m.data, &m.blocks);
  m.newton = std::make_unique<ForwardNewtonMatrix>(&m.blocks, m.nq, m.nl, m.ggl);
  m.augmented = std::make_unique<AugmentedSolver>(model);
}

ForwardIntegrator::~ForwardIntegrator() = default;

const DescriptorModel& ForwardIntegrator::model() const { return impl_->model; }
const IntegratorOptions& ForwardIntegrator::options() const { return impl_->options; }
int ForwardIntegrator::num_segments() const { return impl_->num_segments; }
double ForwardIntegrator::segment_begin(int k) const { return impl_->segments.at(k)->t_begin; }
double ForwardIntegrator::segment_end(int k) const { return impl_->segments.at(k)->t_end; }
void* ForwardIntegrator::segment_memory(int k) { return impl_->segments.at(k)->mem.get(); }
const std::vector<double>& ForwardIntegrator::segment_breakpoints(int k) const {
  return impl_->segments.at(k)->stops;
}
int ForwardIntegrator::segment_first_control_piece(int k) const {
  return impl_->segments.at(k)->first_piece;
}
const ConsistentState& ForwardIntegrator::segment_begin_state(int k) const {
  return impl_->segments.at(k)->begin_state;
}
const ConsistentState& ForwardIntegrator::segment_end_state(int k) const {
  return impl_->segments.at(k)->end_state;
}
SUNContext ForwardIntegrator::sun_context() const { return impl_->ctx.get(); }
void ForwardIntegrator::set_deadline(std::chrono::steady_clock::time_point deadline) {
  impl_->deadline.Set(deadline);
}
std::chrono::steady_clock::time_point ForwardIntegrator::deadline() const {
  return impl_->deadline.at();
}
int ForwardIntegrator::size() const { return impl_->n; }
int ForwardIntegrator::offset_v() const { return impl_->nq; }
int ForwardIntegrator::offset_lambda() const { return 2 * impl_->nq; }
int ForwardIntegrator::offset_mu() const { return impl_->ggl ? 2 * impl_->nq + impl_->nl : -1; }

ConsistentState ForwardIntegrator::MakeConsistent(
    double t, const Eigen::VectorXd& q0, const Eigen::VectorXd& v0, const ControlFunction& u,
    const std::vector<int>& held_q, const std::vector<int>& held_v, double max_correction) const {
  const Impl& m = *impl_;
  if (u.nu() != m.nu)
    throw common::InputError(
        "control", "has " + std::to_string(u.nu()) + " inputs, the model " + std::to_string(m.nu));
  // The right-limit value at a breakpoint: the segment index counts the breakpoints <= t.
  const std::vector<double> bps = u.Breakpoints();
  const int segment = static_cast<int>(std::upper_bound(bps.begin(), bps.end(), t) - bps.begin());
  Eigen::VectorXd uv;
  u.Eval(t, segment, &uv, nullptr);
  ConsistencyOptions co;
  co.max_correction = max_correction;
  return ProjectToConsistentState(m.model, t, q0, v0, uv, held_q, held_v, co);
}

// ---- the phases of Solve ---------------------------------------------------------------------

void ForwardIntegrator::Impl::CheckSolveInputs(const ConsistentState& x0, double tf,
                                               const ControlFunction& u,
                                               const std::vector<double>& output_times,
                                               const QuadratureIntegrand* quadrature) const {
  if (u.nu() != nu)
    throw common::InputError(
        "control", "has " + std::to_string(u.nu()) + " inputs, the model " + std::to_string(nu));
  if (x0.q.size() != nq || x0.v.size() != nq || x0.a.size() != nq || x0.lambda.size() != nl)
    throw common::InputError("initial state", "q, v, a must have " + std::to_string(nq) +
                                          " entries and lambda " + std::to_string(nl) +
                                          " (use MakeConsistent)");
  const double t0 = x0.t;
  if (!(tf > t0))
    throw common::InputError("time horizon", "tf = " + common::FormatShort(tf) + " must exceed t0 = " + common::FormatShort(t0));
  const double eps = 1e-12 * std::max({1.0, std::abs(t0), std::abs(tf)});
  for (size_t j = 0; j < output_times.size(); ++j) {
    const double t = output_times[j];
    if (!(t >= t0 - eps && t <= tf + eps))
      throw common::InputError("output times",
                       "t = " + common::FormatShort(t) + " outside [" + common::FormatShort(t0) + ", " + common::FormatShort(tf) + "]");
    if (j > 0 && t < output_times[j - 1])
      throw common::InputError("output times", "must be non-decreasing (t[" + std::to_string(j) + "] = " +
                                           common::FormatShort(t) + " < " + common::FormatShort(output_times[j - 1]) + ")");
  }
  if (quadrature && quadrature->size() < 0) throw common::InputError("quadrature", "negative size");
}

// Restarts at the jumps of u (and, by default, at every breakpoint); the continuous
// breakpoints crossed without a restart are the segments' stops.
ForwardIntegrator::Impl::SegmentPlan ForwardIntegrator::Impl::SplitSegments(
    const ControlFunction& u, double t0, double tf) const {
  SegmentPlan plan;
  plan.eps = 1e-12 * std::max({1.0, std::abs(t0), std::abs(tf)});
  plan.breakpoints = u.Breakpoints();
  plan.bounds = {t0};
  plan.stops.resize(1);
  for (size_t i = 0; i < plan.breakpoints.size(); ++i) {
    const double b = plan.breakpoints[i];
    const double last = plan.stops.back().empty() ? plan.bounds.back() : plan.stops.back().back();
    if (!(b > t0 + plan.eps && b < tf - plan.eps && b > last + plan.eps)) continue;
    if (!options.restart_at_continuous_breakpoints && u.IsContinuousAt(static_cast<int>(i))) {
      plan.stops.back().push_back(b);
    } else {
      plan.bounds.push_back(b);
      plan.stops.emplace_back();
    }
  }
  plan.bounds.push_back(tf);
  return plan;
}

// The solve's state and the output arrays (NaN until sampled).
void ForwardIntegrator::Impl::BeginSolve(const ControlFunction& u,
                                         const QuadratureIntegrand* integrand, double t0,
                                         double tf, const std::vector<double>& output_times,
                                         Trajectory* out) {
  control = &u;
  quadrature = integrand && integrand->size() > 0 ? integrand : nullptr;
  callback_error.clear();
  deadline.Reset();
  num_segments = 0;
  horizon = tf - t0;
  const int nt = static_cast<int>(output_times.size());
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  out->t = output_times;
  out->u.setConstant(nu, nt, kNaN);
  out->q.setConstant(nq, nt, kNaN);
  out->v.setConstant(nq, nt, kNaN);
  out->lambda.setConstant(nl, nt, kNaN);
  out->phi_norm.setConstant(nt, kNaN);
  out->phi_dot_norm.setConstant(nt, kNaN);
  out->quadratures.assign(quadrature ? quadrature->size() : 0, 0.0);
  out->stats = IntegratorStats();
}

IntegrationResult ForwardIntegrator::Impl::Failure(const SegmentPlan& plan, int k, double t,
                                                   const std::string& what) const {
  IntegrationResult result;
  const int nseg = plan.size();
  if (deadline.hit()) {
    result.status = IntegrationStatus::kTimeLimit;
    result.message = "time limit reached during the forward solve at t = " +
                     common::FormatShort(deadline.t()) + " (segment " + std::to_string(k + 1) +
                     " of " + std::to_string(nseg) + ")";
    return result;
  }
  result.status = IntegrationStatus::kFailure;
  result.message = "forward integration failed at t = " + common::FormatShort(t) +
                   " in segment " + std::to_string(k + 1) + " of " + std::to_string(nseg) +
                   " [" + common::FormatShort(plan.bounds[k]) + ", " +
                   common::FormatShort(plan.bounds[k + 1]) + "]: " + what;
  if (!callback_error.empty()) result.message += " (" + callback_error + ")";
  return result;
}

// The right limit at the breakpoint where segment s begins: q, v continuous, a and lambda from
// the new segment's u. q, v are consistent up to the integration error: a few Gauss-Newton
// steps on the prepared augmented system; the full projection (with its diagnostics) if they
// fail. s.begin_state holds the left limit.
void ForwardIntegrator::Impl::RestartAtBreakpoint(const Segment& s, ConsistentState* state) {
  Eigen::VectorXd uk;
  control->Eval(s.t_begin, s.control_segment, &uk, nullptr);
  ConsistencyOptions co;
  co.max_correction = std::numeric_limits<double>::infinity();
  state->t = s.t_begin;
  const double tol = co.position_tolerance * std::max(1.0, state->q.lpNorm<Eigen::Infinity>());
  if (!augmented->Project(tol, co.max_iterations, uk, &state->q, &state->v, &state->lambda,
                          &state->a))
    *state = ProjectToConsistentState(model, s.t_begin, s.begin_state.q, s.begin_state.v, uk, {},
                                      {}, co);
}

// Segment k of the plan, ready to integrate from *state (made the right limit at its begin for
// k > 0). Returns the segment, or null with *error.
ForwardIntegrator::Impl::Segment* ForwardIntegrator::Impl::StartSegment(
    const SegmentPlan& plan, int k, bool record, const std::vector<double>& integrals,
    ConsistentState* state, std::string* error) {
  Segment* s = GetSegment(k, error);
  if (!s) return nullptr;
  num_segments = k + 1;
  s->t_begin = plan.bounds[k];
  s->t_end = plan.bounds[k + 1];
  s->stops = plan.stops[k];
  s->first_piece = plan.PieceAt(s->t_begin);
  s->control_segment = s->first_piece;
  if (k > 0) {
    s->begin_state = *state;  // the left limit, kept for the fallback
    try {
      RestartAtBreakpoint(*s, state);
    } catch (const std::exception& e) {
      *error = std::string("restart at the breakpoint: ") + e.what();
      return nullptr;
    }
  }
  s->begin_state = *state;
  s->log.Clear();
  quad_start = integrals;
  if (!(*error = InitSegment(s, *state, record)).empty()) return nullptr;
  s->t_reached = s->t_begin;
  return s;
}

// One IDAS call towards tout (IDA_NORMAL; the stop time keeps it inside the segment), with what
// is left of max_steps for the segment.
int ForwardIntegrator::Impl::Advance(Segment* s, double tout, bool record) {
  void* mem = s->mem.get();
  long steps = 0;
  IDAGetNumSteps(mem, &steps);
  IDASetMaxNumSteps(mem, std::max(1L, options.max_steps - steps));
  if (record) {
    int ncheck = 0;
    return IDASolveF(mem, tout, &s->t_reached, s->y.get(), s->yp.get(), IDA_NORMAL, &ncheck);
  }
  return IDASolve(mem, tout, &s->t_reached, s->y.get(), s->yp.get(), IDA_NORMAL);
}

// What a failed IDAS call on s said, at the time IDAS reached.
ForwardIntegrator::Impl::SegmentError ForwardIntegrator::Impl::IdaFailure(const Segment& s,
                                                                          int flag,
                                                                          const char* call) const {
  void* mem = s.mem.get();
  SegmentError e;
  e.t = s.t_reached;
  IDAGetCurrentTime(mem, &e.t);
  e.what = std::string(call) + " returned " + IdaFlagName(flag);
  if (!s.log.last().empty()) e.what += ": " + s.log.last();
  long steps = 0;
  IDAGetNumSteps(mem, &steps);
  if (flag == IDA_TOO_MUCH_WORK && steps >= options.max_steps)
    e.what += " (max_steps = " + std::to_string(options.max_steps) + " per segment)";
  return e;
}

// Integrates segment s from its begin state to its end, sampling the outputs on it from
// *next_out on: [t_begin, t_end) with the right limit at t_begin, and t_end too on the last
// segment. Continuous breakpoints inside the segment are crossed without stopping there: IDAS's
// re-integration between adjoint checkpoints must reproduce the forward steps, and it knows no
// stops but the segment end (with stops at the nodes it took other steps and overran its
// per-checkpoint storage). The callbacks take the piece of u from t (Segment::PieceAt).
bool ForwardIntegrator::Impl::IntegrateSegment(Segment* s, bool last, double eps, bool record,
                                               const std::vector<double>& output_times,
                                               int* next_out, Trajectory* out,
                                               SegmentError* error) {
  void* mem = s->mem.get();
  const char* solve_call = record ? "IDASolveF" : "IDASolve";
  const int nt = static_cast<int>(output_times.size());
  bool stepped = false;
  for (; *next_out < nt; ++*next_out) {
    const double t = output_times[*next_out];
    if (!(last ? t <= s->t_end + eps : t < s->t_end - eps)) break;
    if (t <= s->t_begin + eps && !stepped) {
      Sample(*s, s->t_begin, s->begin_state.q, s->begin_state.v, s->begin_state.lambda,
             *next_out, out);
      continue;
    }
    const double tout = std::min(std::max(t, s->t_begin), s->t_end);
    if (tout > s->t_reached || !stepped) {
      const int flag = Advance(s, tout, record);
      if (flag < 0) {
        *error = IdaFailure(*s, flag, solve_call);
        return false;
      }
      stepped = true;
    } else if (IDAGetDky(mem, tout, 0, s->y.get()) < 0) {
      // Already integrated past tout (duplicate output time): interpolated, or failed.
      *error = IdaFailure(*s, -1, "IDAGetDky");
      return false;
    }
    Unpack(s->y.get(), &sample_q, &sample_v, &sample_l);
    Sample(*s, t, sample_q, sample_v, sample_l, *next_out, out);
  }
  // Up to the segment end (IDASetStopTime: exactly, not overshooting the breakpoint).
  if (!stepped || s->t_reached < s->t_end) {
    const int flag = Advance(s, s->t_end, record);
    if (flag < 0) {
      *error = IdaFailure(*s, flag, solve_call);
      return false;
    }
  }
  s->end_state.t = s->t_end;
  Unpack(s->y.get(), &s->end_state.q, &s->end_state.v, &s->end_state.lambda);
  s->end_state.a = AsEigen(s->yp.get()).segment(nq, nq);
  return true;
}

// The integrals up to the end of segment s into out->quadratures, read at t_end explicitly:
// after IDASolveF returned at an output time just before the segment end, the call that
// reaches the stop time can leave IDAGetQuad's time at that output time, and the segment's
// integral would miss its last part.
bool ForwardIntegrator::Impl::AccumulateQuadratures(Segment* s, Trajectory* out,
                                                    SegmentError* error) {
  const int nquad = static_cast<int>(out->quadratures.size());
  if (nquad == 0) return true;
  if (IDAGetQuadDky(s->mem.get(), s->t_end, 0, s->yq.get()) < 0) {
    *error = IdaFailure(*s, -1, "IDAGetQuadDky");
    return false;
  }
  auto yq = AsEigen(s->yq.get());
  const bool total = options.quadrature_across_segments;  // yq is the running total
  for (int i = 0; i < nquad; ++i) out->quadratures[i] = yq[i] + (total ? 0.0 : quad_start[i]);
  return true;
}

IntegrationResult ForwardIntegrator::Solve(const ConsistentState& x0, double tf,
                                           const ControlFunction& u,
                                           const std::vector<double>& output_times,
                                           const QuadratureIntegrand* quadrature, Trajectory* out,
                                           bool record_for_adjoint) {
  Impl& m = *impl_;
  m.CheckSolveInputs(x0, tf, u, output_times, quadrature);  // common::InputError
  const Impl::SegmentPlan plan = m.SplitSegments(u, x0.t, tf);
  const int nseg = plan.size();
  m.BeginSolve(u, quadrature, x0.t, tf, output_times, out);
  ConsistentState state = x0;
  int next_out = 0;
  int k = 0;
  // User code (control, quadrature) may throw outside the IDAS callbacks too (sampling, restart):
  // that is a failed solve, reported, not an exception.
  try {
    for (; k < nseg; ++k) {
      std::string start_error;
      Impl::Segment* s =
          m.StartSegment(plan, k, record_for_adjoint, out->quadratures, &state, &start_error);
      if (!s) return m.Failure(plan, k, plan.bounds[k], start_error);
      Impl::SegmentError error;
      if (!m.IntegrateSegment(s, k + 1 == nseg, plan.eps, record_for_adjoint, output_times,
                              &next_out, out, &error) ||
          !m.AccumulateQuadratures(s, out, &error))
        return m.Failure(plan, k, error.t, error.what);
      state = s->end_state;
      out->stats.Add(CollectStats(s->mem.get()));
    }
  } catch (const std::exception& e) {
    return m.Failure(plan, std::min(k, nseg - 1), k < nseg ? plan.bounds[k] : tf, e.what());
  }
  return IntegrationResult();
}

}  // namespace dae
