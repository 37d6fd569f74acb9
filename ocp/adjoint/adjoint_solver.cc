#include "ocp/adjoint/adjoint_solver.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>

#include <idas/idas.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include "common/format_number.h"
#include "common/deadline.h"
#include "dae/idas_util.h"
#include "common/input_error.h"
#include "dae/model_tangent.h"

namespace ocp {

namespace {
constexpr int kAttempts = 3;  // first-step strategies per backward segment

// 4-point Gauss-Legendre on [-1, 1]: exact for degree 7.
constexpr double kGaussX[4] = {-0.8611363115940526, -0.3399810435848563, 0.3399810435848563,
                               0.8611363115940526};
constexpr double kGaussW[4] = {0.3478548451374538, 0.6521451548625461, 0.6521451548625461,
                               0.3478548451374538};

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
    Eigen::VectorXd gauss_sum;  // the gradient integral of the current backward solve (Gauss)
    Eigen::VectorXd sensitivity_sum;  // the parameter integrals, then the time-scaling one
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
  // SolveFrom: the terminal gradient (h_q, h_v) at its start instead of the cost's, and the
  // forward state (q, v) at its start time.
  const Eigen::VectorXd* start_h_q = nullptr;
  const Eigen::VectorXd* start_h_v = nullptr;
  const Eigen::VectorXd* start_q = nullptr;
  const Eigen::VectorXd* start_v = nullptr;
  double start_t = NAN;
  // Sensitivities (set_sensitivities): the totals of the current Solve.
  const Problem* sens_problem = nullptr;
  const std::vector<ProblemTangent>* tangents = nullptr;
  bool time_scaling = false;
  bool sensitivities() const { return tangents || time_scaling; }
  int num_sensitivities() const {
    return (tangents ? static_cast<int>(tangents->size()) : 0) + (time_scaling ? 1 : 0);
  }
  Eigen::VectorXd sensitivity_total;
  dae::NVectorPtr fwd_y, fwd_yp;  // the forward solution at a Gauss point
  Eigen::VectorXd sens_lambda, sens_accel, sens_u;
  std::string sensitivity_error;  // of the current Solve
  void SensitivityPoint(Segment* s, double t, int piece, const Eigen::VectorXd& a, double weight);
  Eigen::VectorXd GeneralControlGradient(Segment* s, double t, int piece);
  std::string general_error;  // of the current Solve
  void BoundarySensitivity(const ForwardPoint& x, const ProjectedAdjoint& start, bool last);

  // The outputs a backward segment [tb, te] records: (tb, te), plus te on the last segment
  // (tb, the right limit, after the segment's solve).
  struct OutputWindow {
    double tb, te;
    bool last;
    double eps;
    bool Holds(double t) const { return t >= tb - eps && !(!last && t >= te - eps); }
  };

  // The phases of Solve, in order.
  void BeginSolve(const dae::ControlFunction& u);
  std::string CheckRecording(double eps, int* segment) const;
  void BeginOutputs(const std::vector<double>& output_times, AdjointTrajectory* trajectory);
  void SetUpSegment(Segment* s);
  std::string ProjectAdjointStart(const Segment& s, bool last_segment,
                                  const Eigen::VectorXd& a_plus, ProjectedAdjoint* start,
                                  double* scale, AdjointResult* result);
  std::string JumpStart(const Segment& s, double t, bool at_end, const Eigen::VectorXd& q,
                        const Eigen::VectorXd& v, const Eigen::VectorXd& a_plus,
                        const Eigen::VectorXd* h_q, const Eigen::VectorXd* h_v,
                        ProjectedAdjoint* start, double* scale, AdjointResult* result);
  std::string IntegrateBackward(Segment* s, const ProjectedAdjoint& start, double scale,
                                const OutputWindow& window,
                                const std::vector<double>& output_times,
                                AdjointTrajectory* trajectory, int* next_out,
                                AdjointResult* result);
  std::string StepBackward(Segment* s, const OutputWindow& window,
                           const std::vector<double>& output_times,
                           AdjointTrajectory* trajectory, int* next_out);
  void GaussStep(Segment* s, void* bmem, double lo, double hi);
  std::string SolveBackwardToOutputs(Segment* s, const OutputWindow& window,
                                     const std::vector<double>& output_times,
                                     AdjointTrajectory* trajectory, int* next_out, bool* retry);
  std::string AccumulateGradient(Segment* s, Eigen::VectorXd* gradient, Eigen::VectorXd* a_plus);
  void RecordOutput(AdjointTrajectory* trajectory, int col, const Eigen::VectorXd& a, double t,
                    int piece);
  AdjointResult Failure(AdjointResult* result, int k, const std::string& what) const;

  // attempt 0, 1, 2: the preferred first step, the other strategy, a thousand times smaller.
  std::string Prepare(Segment* s, const ProjectedAdjoint& start, double t_end, double scale,
                      int attempt);
  std::string CreateBackwardProblem(Segment* s, void* mem, const ProjectedAdjoint& start,
                                    double t_end);
  std::string ReinitBackwardProblem(Segment* s, const ProjectedAdjoint& start, double t_end);
  void SetFirstStep(Segment* s, double t_end, int attempt);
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
    m.callback_error = std::string("adjoint residual at t = ") + common::FormatShort(t) + ": " + e.what();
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
    m.callback_error = std::string("adjoint Jacobian at t = ") + common::FormatShort(t) + ": " + e.what();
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
    m.callback_error = std::string("gradient quadrature at t = ") + common::FormatShort(t) + ": " + e.what();
    return -1;
  }
}

// ---- set-up of one backward problem ----------------------------------------------------------

// Segment s's backward problem, ready to start from `start` at t_end with the first-step
// strategy `attempt`: created on first use of the forward memory, re-initialised after.
std::string AdjointSolver::Impl::Prepare(Segment* s, const ProjectedAdjoint& start, double t_end,
                                         double scale, int attempt) {
  void* mem = forward->segment_memory(s->k);
  const dae::IntegratorOptions& fo = forward->options();
  const double rtol = options.rtol > 0.0 ? options.rtol : fo.rtol;
  const double atol = (options.atol > 0.0 ? options.atol : fo.atol) * scale;
  std::string err = s->mem != mem || s->which < 0 ? CreateBackwardProblem(s, mem, start, t_end)
                                                  : ReinitBackwardProblem(s, start, t_end);
  if (!err.empty()) return err;
  const int n = adjoint.size(), nq = adjoint.nq();
  auto at = dae::AsEigen(s->atolB.get());
  at.segment(0, nq).setConstant(atol * (adjoint.ggl() ? 1.0 : fo.velocity_atol_factor));
  at.segment(nq, nq).setConstant(atol);
  at.segment(2 * nq, n - 2 * nq).setConstant(atol * fo.multiplier_atol_factor);
  this->rtol = rtol;
  horizon = param.tf() - param.t0();
  if (!(err = dae::IdaCheck(IDAWFtolerances(IDAGetAdjIDABmem(mem, s->which), &Impl::ErrorWeights),
                            "IDAWFtolerances (backward)"))
           .empty())
    return err;
  SetFirstStep(s, t_end, attempt);
  IDASetMaxNumStepsB(mem, s->which, fo.max_steps);
  if (s->quad_size > 0) {
    IDASetQuadErrConB(mem, s->which, options.quadrature_error_control ? SUNTRUE : SUNFALSE);
    if (!(err = dae::IdaCheck(IDAQuadSStolerancesB(mem, s->which, rtol, atol),
                              "IDAQuadSStolerancesB"))
             .empty())
      return err;
  }
  return "";
}

// The first use of the forward memory mem: the backward problem inside it (the forward's
// context), its KLU solver and Jacobian, the error-test set, the quadrature (without Gauss).
std::string AdjointSolver::Impl::CreateBackwardProblem(Segment* s, void* mem,
                                                       const ProjectedAdjoint& start,
                                                       double t_end) {
  const int n = adjoint.size(), nq = adjoint.nq();
  const dae::IntegratorOptions& fo = forward->options();
  std::string err;
  auto check = [&](int flag, const char* call) {
    err = dae::IdaCheck(flag, call);
    return err.empty();
  };
  SUNContext c = forward->sun_context();
  s->mem = mem;
  s->yB = dae::MakeNVector(n, c);
  s->ypB = dae::MakeNVector(n, c);
  s->idB = dae::MakeNVector(n, c);
  s->atolB = dae::MakeNVector(n, c);
  s->dky = dae::MakeNVector(n, c);
  s->qB = dae::MakeNVector(s->nquad, c);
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
    s->quad_size = s->nquad;
  }
  return "";
}

// A later solve on the same forward memory: IDAReInitB at `start`, the quadrature resized when
// the segment spans a different number of control pieces than last time, and restarted at 0.
std::string AdjointSolver::Impl::ReinitBackwardProblem(Segment* s, const ProjectedAdjoint& start,
                                                       double t_end) {
  void* mem = s->mem;
  const int nquad = s->nquad;
  std::string err;
  auto check = [&](int flag, const char* call) {
    err = dae::IdaCheck(flag, call);
    return err.empty();
  };
  dae::AsEigen(s->yB.get()) = start.a;
  dae::AsEigen(s->ypB.get()) = start.a_dot;
  if (!check(IDAReInitB(mem, s->which, t_end, s->yB.get(), s->ypB.get()), "IDAReInitB"))
    return err;
  const int wanted = s->gauss() ? -1 : nquad;
  if (s->quad_size != wanted) {
    // A quadrature of the new size (IDAQuadInitB again after freeing the old one), or none
    // (Gauss).
    if (s->quad_size > 0) IDAQuadFree(IDAGetAdjIDABmem(mem, s->which));
    s->quad_size = -1;
    s->qB = dae::MakeNVector(nquad, forward->sun_context());
    dae::AsEigen(s->qB.get()).setZero();
    if (wanted > 0) {
      if (!check(IDAQuadInitB(mem, s->which, &Impl::QuadratureRhs, s->qB.get()), "IDAQuadInitB"))
        return err;
      s->quad_size = nquad;
    }
  }
  dae::AsEigen(s->qB.get()).setZero();
  if (s->quad_size > 0 && !check(IDAQuadReInitB(mem, s->which, s->qB.get()), "IDAQuadReInitB"))
    return err;
  return "";
}

// First step. GGL: the forward's step at the segment end, the time scale of the solution there
// (IDAS's own estimate from |a'| alone takes ~10 % more steps). Index 3: IDAS's estimate; the
// forward's step can be too large for a backward start at order 1 (on PD-2b: error-test
// failures down to hmin at the first node). attempt 1 takes the other strategy,
// attempt 2 a thousand times smaller.
void AdjointSolver::Impl::SetFirstStep(Segment* s, double t_end, int attempt) {
  void* mem = s->mem;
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
void AdjointSolver::set_sensitivities(const Problem* problem,
                                      const std::vector<ProblemTangent>* tangents,
                                      bool time_scaling) {
  if (tangents && !problem)
    throw common::InputError("adjoint sensitivities", "tangents need their problem");
  impl_->sens_problem = problem;
  impl_->tangents = tangents && !tangents->empty() ? tangents : nullptr;
  impl_->time_scaling = time_scaling;
}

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


// ---- the phases of Solve ---------------------------------------------------------------------

void AdjointSolver::Impl::BeginSolve(const dae::ControlFunction& u) {
  control = &u;
  sensitivity_total.setZero(num_sensitivities());
  sensitivity_error.clear();
  general_error.clear();
  cache_valid = false;
  callback_error.clear();
  deadline.Reset();
}

// *result as failed in segment k (0-based) because of `what`; a copy to return.
AdjointResult AdjointSolver::Impl::Failure(AdjointResult* result, int k,
                                           const std::string& what) const {
  const int nseg = forward->num_segments();
  result->ok = false;
  // The deadline, seen here or by the forward integrator's re-integration between checkpoints.
  if (deadline.hit() || deadline.Passed()) {
    result->time_limit = true;
    const double t = deadline.hit() ? deadline.t() : (k < nseg ? forward->segment_end(k) : 0.0);
    result->message = "time limit reached during the backward solve at t = " +
                      common::FormatShort(t) + " (segment " + std::to_string(k + 1) + " of " +
                      std::to_string(nseg) + ")";
    return *result;
  }
  result->message = "adjoint integration failed in segment " + std::to_string(k + 1) + " of " +
                    std::to_string(nseg) + ": " + what;
  if (!callback_error.empty()) result->message += " (" + callback_error + ")";
  return *result;
}

// Whether the recorded forward solution is one of this parameterisation's controls, on
// segments the adjoint can integrate: "" or what is wrong, with the segment in *segment.
std::string AdjointSolver::Impl::CheckRecording(double eps, int* segment) const {
  const dae::ForwardIntegrator& fwd = *forward;
  const int nseg = fwd.num_segments();
  const double t0 = fwd.segment_begin(0), tf = fwd.segment_end(nseg - 1);
  int pieces = 0;
  for (int k = 0; k < nseg; ++k) {
    if (fwd.segment_breakpoints(k).empty()) {
      ++pieces;
      continue;
    }
    pieces += 1 + static_cast<int>(fwd.segment_breakpoints(k).size());
    // Index 3: a_q jumps where lambda' does, i.e. where du/dt does; the cubic spline is C2.
    if (!adjoint.ggl() && param.kind() != ControlKind::kCubicSpline) {
      *segment = k;
      return "index 3 needs a restart at every control node "
             "(IntegratorOptions::restart_at_continuous_breakpoints): its adjoint jumps "
             "there (a_q, with lambda')";
    }
  }
  if (param.intervals() != pieces || std::abs(param.t0() - t0) > eps ||
      std::abs(param.tf() - tf) > eps) {
    *segment = 0;
    return "the forward solution has " + std::to_string(pieces) + " control pieces on [" +
           common::FormatShort(t0) + ", " + common::FormatShort(tf) + "], the parameterisation " +
           std::to_string(param.intervals()) + " intervals on [" +
           common::FormatShort(param.t0()) + ", " + common::FormatShort(param.tf()) + "]";
  }
  return "";
}

// The output arrays (NaN until visited) and one backward problem per forward segment.
void AdjointSolver::Impl::BeginOutputs(const std::vector<double>& output_times,
                                       AdjointTrajectory* trajectory) {
  const int nt = static_cast<int>(output_times.size());
  if (trajectory) {
    trajectory->t = output_times;
    trajectory->a.setConstant(adjoint.size(), nt, NAN);
    trajectory->stationarity.setConstant(param.nu(), nt, NAN);
  }
  while (static_cast<int>(segments.size()) < forward->num_segments()) {
    auto s = std::make_unique<Segment>();
    s->owner = this;
    s->k = static_cast<int>(segments.size());
    segments.push_back(std::move(s));
  }
}

// Output column col: the adjoint a at t and the stationarity residual g_u - B^T a_v there.
void AdjointSolver::Impl::RecordOutput(AdjointTrajectory* trajectory, int col,
                                       const Eigen::VectorXd& a, double t, int piece) {
  const int nq = adjoint.nq();
  Eigen::VectorXd uu, gu;
  control->Eval(t, piece, &uu, nullptr);
  const Eigen::VectorXd z = Eigen::VectorXd::Zero(nq);
  cost.RunningGradient(z, z, Eigen::VectorXd::Zero(adjoint.nlambda()), uu, nullptr, nullptr,
                       nullptr, &gu);
  trajectory->a.col(col) = a;
  trajectory->stationarity.col(col) =
      gu - adjoint.model().input_matrix().transpose() * a.segment(nq, nq);
}

// Segment k's control pieces and the basis functions its gradient integral covers.
void AdjointSolver::Impl::SetUpSegment(Segment* s) {
  s->first_piece = forward->segment_first_control_piece(s->k);
  s->breakpoints = forward->segment_breakpoints(s->k);
  s->first_basis = param.first_basis(s->first_piece);
  s->nquad =
      (param.first_basis(s->last_piece()) + param.num_active() - s->first_basis) * param.nu();
  s->gauss_sum.resize(s->gauss() ? s->nquad : 0);
}

// The adjoint at the end te of segment s, consistent with the adjoint constraints: from the
// terminal cost on the last segment (which also fixes the tolerance scale *scale), else from
// the adjoint a_plus at the begin of the segment after it (the breakpoint conditions).
std::string AdjointSolver::Impl::ProjectAdjointStart(const Segment& s, bool last_segment,
                                                     const Eigen::VectorXd& a_plus,
                                                     ProjectedAdjoint* start, double* scale,
                                                     AdjointResult* result) {
  const dae::ConsistentState& xe = forward->segment_end_state(s.k);
  ForwardPoint x;
  x.t = forward->segment_end(s.k);
  x.q = xe.q;
  x.v = xe.v;
  x.lambda = xe.lambda;
  int piece = s.last_piece();
  if (last_segment && start_q) {  // SolveFrom inside or at the end of the segment
    x.t = start_t;
    x.q = *start_q;
    x.v = *start_v;
    piece = s.PieceAt(std::nextafter(start_t, -INFINITY));
    Eigen::VectorXd uu;
    control->Eval(x.t, piece, &uu, nullptr);
    x.lambda = adjoint.ForwardLambda(x.q, x.v, x.lambda, uu);
  }
  control->Eval(x.t, piece, &x.u, &x.u_dot);
  try {
    if (last_segment) {
      Eigen::VectorXd h_q, h_v;
      if (start_h_q) {
        h_q = *start_h_q;
        h_v = *start_h_v;
      } else {
        cost.TerminalGradient(x.q, x.v, &h_q, &h_v);
      }
      projector.Terminal(x, h_q, h_v, options.terminal, start);
      *scale = std::max(1.0, start->a.segment(0, 2 * adjoint.nq()).lpNorm<Eigen::Infinity>());
    } else {
      projector.Breakpoint(x, a_plus, options.breakpoints, start);
    }
  } catch (const std::exception& e) {
    return std::string("projection of the adjoint: ") + e.what();
  }
  if (!start->a.allFinite()) return "the projected adjoint is not finite";
  if (tangents) BoundarySensitivity(x, *start, last_segment);
  result->max_projection_residual = std::max(
      {result->max_projection_residual, start->position_residual, start->velocity_residual});
  cache_valid = false;  // the projection moved the AdjointDae's forward point
  return "";
}

// Integrates segment s backward from `start` at its end to its begin, with up to kAttempts
// first steps (Prepare: IDAS's first backward step after a restart is the fragile one, index 3
// especially), recording the outputs in (tb, te] from *next_out down. Returns "" or what failed.
std::string AdjointSolver::Impl::IntegrateBackward(Segment* s, const ProjectedAdjoint& start,
                                                   double scale, const OutputWindow& window,
                                                   const std::vector<double>& output_times,
                                                   AdjointTrajectory* trajectory, int* next_out,
                                                   AdjointResult* result) {
  const int first_out = *next_out;
  std::string what;
  for (int attempt = 0; attempt < kAttempts; ++attempt) {
    *next_out = first_out;
    s->gauss_sum.setZero();
    s->sensitivity_sum.setZero(num_sensitivities());
    const std::string err = Prepare(s, start, window.te, scale, attempt);
    if (!err.empty()) return err;
    current = s;
    s->log.Clear();
    what.clear();
    ++result->attempts;
    for (; trajectory && *next_out >= 0; --*next_out) {
      const double t = output_times[*next_out];
      if (!window.Holds(t) || t < window.te - window.eps) break;
      RecordOutput(trajectory, *next_out, start.a, window.te, s->last_piece());
    }
    if (s->gauss()) {
      what = StepBackward(s, window, output_times, trajectory, next_out);
    } else {
      bool retry = true;
      what = SolveBackwardToOutputs(s, window, output_times, trajectory, next_out, &retry);
      if (!retry) return what;
    }
    current = nullptr;
    if (what.empty() || deadline.hit()) break;
    if (!s->log.last().empty()) what += ": " + s->log.last();
  }
  return what;
}

// One backward step at a time (the same steps as IDA_NORMAL), the gradient integral of each
// step by GaussStep; IDASolveB stops exactly at tb, the first checkpoint of the segment's
// forward memory.
std::string AdjointSolver::Impl::StepBackward(Segment* s, const OutputWindow& window,
                                              const std::vector<double>& output_times,
                                              AdjointTrajectory* trajectory, int* next_out) {
  void* mem = s->mem;
  void* bmem = IDAGetAdjIDABmem(mem, s->which);
  const double tb = window.tb, eps = window.eps;
  double t_prev = window.te;
  while (t_prev > tb + eps) {
    if (deadline.PassedAt(t_prev)) return "deadline";
    const int flag = IDASolveB(mem, tb, IDA_ONE_STEP);
    if (flag < 0) return std::string("IDASolveB returned ") + dae::IdaFlagName(flag);
    double tn = t_prev;
    IDAGetCurrentTime(bmem, &tn);
    if (tn < tb) tn = tb;
    GaussStep(s, bmem, tn, t_prev);
    for (; trajectory && *next_out >= 0; --*next_out) {
      const double t = output_times[*next_out];
      if (!window.Holds(t) || t <= tb + eps || t < tn) break;
      IDAGetDky(bmem, t, 0, s->dky.get());
      RecordOutput(trajectory, *next_out, dae::AsEigen(s->dky.get()), t, s->PieceAt(t));
    }
    t_prev = tn;
  }
  return "";
}

// The gradient integral on the backward step [lo, hi] (AdjointSolver header, 3): 4-point
// Gauss-Legendre on its parts between control nodes, a_v from the step's interpolation
// polynomial (IDAGetDky), so that the integrand -B^T a_v phi_k is smooth on every part and the
// rule as accurate as IDAS's dense output. IDAS's quadrature (not error-controlled, see
// AdjointOptions) integrated it with the adjoint's steps, which across continuous nodes
// straddle the kinks of phi_k (PD-2b, swing, merged segments: 1.7e-3 of max |dJ/dc|), and from
// a zero start at order 1 at every restart (3.7e-6 with restarts). Against rtol 1e-11: 4.5e-8
// either way.
void AdjointSolver::Impl::GaussStep(Segment* s, void* bmem, double lo, double hi) {
  const int nq = adjoint.nq(), nu = param.nu();
  const auto& bps = s->breakpoints;
  double upper = hi;
  while (upper > lo) {
    const auto it = std::lower_bound(bps.begin(), bps.end(), upper);  // first >= upper
    double lower = lo;
    if (it != bps.begin() && *(it - 1) > lo) lower = *(it - 1);
    const double mid = 0.5 * (lower + upper), half = 0.5 * (upper - lower);
    const int piece = s->PieceAt(mid);
    const int local = param.first_basis(piece) - s->first_basis;
    for (int i = 0; i < 4; ++i) {
      const double t = mid + half * kGaussX[i];
      IDAGetDky(bmem, t, 0, s->dky.get());
      const Eigen::Map<const Eigen::VectorXd> a_v(N_VGetArrayPointer(s->dky.get()) + nq, nq);
      quad_r.noalias() = -(adjoint.model().input_matrix().transpose() * a_v);
      double phi[kMaxActiveBasis];
      param.BasisValues(t, piece, phi);
      if (!cost.general_terms().empty()) quad_r += GeneralControlGradient(s, t, piece);
      for (int j = 0; j < param.num_active(); ++j)
        s->gauss_sum.segment((local + j) * nu, nu) += (half * kGaussW[i] * phi[j]) * quad_r;
      if (sensitivities())
        SensitivityPoint(s, t, piece, dae::AsEigen(s->dky.get()), half * kGaussW[i]);
    }
    upper = lower;
  }
}

// g_u of the cost's general terms at the Gauss point t (their part of the gradient integral;
// the squares' part is exact, ControlTermsGradient): the forward state from IDAS's
// interpolation of the recording, lambda from the augmented system.
Eigen::VectorXd AdjointSolver::Impl::GeneralControlGradient(Segment* s, double t, int piece) {
  const int nq = adjoint.nq(), nu = param.nu();
  Eigen::VectorXd out = Eigen::VectorXd::Zero(nu);
  if (!fwd_y) {
    fwd_y = dae::MakeNVector(forward->size(), forward->sun_context());
    fwd_yp = dae::MakeNVector(forward->size(), forward->sun_context());
  }
  if (!general_error.empty()) return out;
  if (IDAGetAdjY(s->mem, t, fwd_y.get(), fwd_yp.get()) < 0) {
    general_error = "the forward solution at t = " + common::FormatShort(t) +
                    " (IDAGetAdjY) for the gradient of a general running term";
    return out;
  }
  const auto y = dae::AsEigen(fwd_y.get());
  const Eigen::VectorXd q = y.segment(0, nq), v = y.segment(nq, nq);
  Eigen::VectorXd u, lambda, g_u;
  control->Eval(t, piece, &u, nullptr);
  try {
    adjoint.augmented().Solve(q, v, u, &lambda, nullptr);
    for (const RunningFunction& f : cost.general_terms()) {
      f(q, v, lambda, u, nullptr, nullptr, nullptr, &g_u);
      out += g_u;
    }
  } catch (const std::exception& e) {
    general_error = std::string("a general running term: ") + e.what();
  }
  return out;
}

// The sensitivity integrands at the Gauss point t of piece `piece` with the adjoint a, times
// the rule's weight: per tangent g_p + a^T F_p, then a_q^T v + a_v^T M v' (the time scaling:
// F_y' y' with q' = v, as the augmented system's v' and lambda stand for the forward's).
void AdjointSolver::Impl::SensitivityPoint(Segment* s, double t, int piece,
                                           const Eigen::VectorXd& a, double weight) {
  const int nq = adjoint.nq(), nl = adjoint.nlambda();
  const dae::DescriptorModel& model = adjoint.model();
  if (!fwd_y) {
    fwd_y = dae::MakeNVector(forward->size(), forward->sun_context());
    fwd_yp = dae::MakeNVector(forward->size(), forward->sun_context());
  }
  if (!sensitivity_error.empty()) return;
  if (IDAGetAdjY(s->mem, t, fwd_y.get(), fwd_yp.get()) < 0) {
    sensitivity_error = "the forward solution at t = " + common::FormatShort(t) +
                        " (IDAGetAdjY) for the parameter sensitivities";
    return;
  }
  const auto y = dae::AsEigen(fwd_y.get());
  const Eigen::VectorXd q = y.segment(0, nq), v = y.segment(nq, nq);
  control->Eval(t, piece, &sens_u, nullptr);
  try {
    adjoint.augmented().Solve(q, v, sens_u, &sens_lambda, &sens_accel);
  } catch (const std::exception& e) {
    sensitivity_error = std::string("the parameter sensitivities: ") + e.what();
    return;
  }
  int k = 0;
  if (tangents) {
    const Eigen::VectorXd mu = adjoint.ggl() ? Eigen::VectorXd(y.segment(2 * nq + nl, nl))
                                             : Eigen::VectorXd();
    for (const ProblemTangent& d : *tangents) {
      const Eigen::VectorXd fp = dae::ResidualTangent(model, d.model, q, v, sens_accel,
                                                      sens_lambda, adjoint.ggl() ? &mu : nullptr);
      double value = a.dot(fp);
      if (HasRunningCostTangent(d))
        value += RunningCostTangent(*sens_problem, d, q, v, sens_lambda, sens_u);
      s->sensitivity_sum[k++] += weight * value;
    }
  }
  if (time_scaling) {
    s->sensitivity_sum[k] +=
        weight * (a.segment(0, nq).dot(v) +
                  a.segment(nq, nq).dot(model.mass_diagonal().cwiseProduct(sens_accel)));
  }
}

// At a segment end x whose adjoint start was projected: the boundary term of the Lagrangian
// for a variation of p, -(nu1^T G_p v + nu2^T Phi_p) (the constraints themselves move, so the
// state's variation is not admissible for the projection), plus h_p at tf.
void AdjointSolver::Impl::BoundarySensitivity(const ForwardPoint& x,
                                              const ProjectedAdjoint& start, bool last) {
  Eigen::VectorXd dphi;
  Eigen::MatrixXd dG;
  for (size_t k = 0; k < tangents->size(); ++k) {
    const ProblemTangent& d = (*tangents)[k];
    dae::ConstraintTangent(adjoint.model(), d.model, x.q, &dphi, &dG);
    double value = 0.0;
    if (start.nu1.size()) value -= start.nu1.dot(dG * x.v);
    if (start.nu2.size()) value -= start.nu2.dot(dphi);
    if (last) value += TerminalCostTangent(*sens_problem, d, x.q, x.v);
    sensitivity_total[k] += value;
  }
}

// With IDAS's quadrature (AdjointOptions::quadrature_error_control): IDA_NORMAL to every output
// time in (tb, te), then to tb. *retry false: a failure another first step cannot mend.
std::string AdjointSolver::Impl::SolveBackwardToOutputs(Segment* s, const OutputWindow& window,
                                                        const std::vector<double>& output_times,
                                                        AdjointTrajectory* trajectory,
                                                        int* next_out, bool* retry) {
  void* mem = s->mem;
  for (; trajectory && *next_out >= 0; --*next_out) {
    const double t = output_times[*next_out];
    if (!window.Holds(t) || t <= window.tb + window.eps) break;  // tb: after the segment's solve
    const int flag = IDASolveB(mem, t, IDA_NORMAL);
    if (flag < 0) return std::string("IDASolveB to an output time returned ") + dae::IdaFlagName(flag);
    double tret = 0.0;
    if (IDAGetB(mem, s->which, &tret, s->yB.get(), s->ypB.get()) < 0) {
      *retry = false;
      return "IDAGetB";
    }
    RecordOutput(trajectory, *next_out, dae::AsEigen(s->yB.get()), t, s->PieceAt(t));
  }
  const int flag = IDASolveB(mem, window.tb, IDA_NORMAL);
  if (flag < 0) return std::string("IDASolveB returned ") + dae::IdaFlagName(flag);
  return "";
}

// The adjoint reached at the segment's begin (*a_plus, for the breakpoint conditions there) and
// the segment's part of the gradient integral added to *gradient.
std::string AdjointSolver::Impl::AccumulateGradient(Segment* s, Eigen::VectorXd* gradient,
                                                    Eigen::VectorXd* a_plus) {
  double tret = 0.0;
  if (IDAGetB(s->mem, s->which, &tret, s->yB.get(), s->ypB.get()) < 0) return "IDAGetB";
  *a_plus = dae::AsEigen(s->yB.get());
  if (sensitivities()) sensitivity_total += s->sensitivity_sum;
  if (s->gauss()) {
    gradient->segment(param.index(s->first_basis, 0), s->nquad) += s->gauss_sum;
  } else {
    if (IDAGetQuadB(s->mem, s->which, &tret, s->qB.get()) < 0) return "IDAGetQuadB";
    gradient->segment(param.index(s->first_basis, 0), s->nquad) += dae::AsEigen(s->qB.get());
  }
  return "";
}

AdjointResult AdjointSolver::SolveFrom(const ParameterizedControl& u, int segment, double t_p,
                                       const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                                       const Eigen::VectorXd& h_q, const Eigen::VectorXd& h_v,
                                       Eigen::VectorXd* gradient) {
  Impl& m = *impl_;
  AdjointResult result;
  const int nq = m.adjoint.nq();
  const dae::ForwardIntegrator& fwd = *m.forward;
  const bool in_segment = segment >= 0 && segment < fwd.num_segments() &&
                          t_p > fwd.segment_begin(segment) && t_p <= fwd.segment_end(segment);
  if (!m.cost.running_terms().empty() || !m.cost.general_terms().empty() || h_q.size() != nq ||
      h_v.size() != nq || q.size() != nq || v.size() != nq || !in_segment) {
    m.BeginSolve(u);
    return m.Failure(&result, std::max(0, segment),
                     "a point functional's adjoint needs a cost without running terms, "
                     "vectors of size nq and a start time in its segment");
  }
  m.start_h_q = &h_q;
  m.start_h_v = &h_v;
  m.start_q = &q;
  m.start_v = &v;
  m.start_t = t_p;
  result = Solve(u, gradient, {}, nullptr, segment, t_p);
  m.start_h_q = m.start_h_v = m.start_q = m.start_v = nullptr;
  m.start_t = NAN;
  return result;
}

// SolveFromPoints' adjoint start at time t of segment s: the points' (h_q, h_v) at t (null:
// none there, the breakpoint conditions alone) added to the right-limit value a_plus and
// projected consistently at the forward state (q, v) at t; at_end: t is the segment's end,
// whose recorded end state and last control piece are the left limits there.
std::string AdjointSolver::Impl::JumpStart(const Segment& s, double t, bool at_end,
                                           const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                                           const Eigen::VectorXd& a_plus,
                                           const Eigen::VectorXd* h_q, const Eigen::VectorXd* h_v,
                                           ProjectedAdjoint* start, double* scale,
                                           AdjointResult* result) {
  const dae::ConsistentState& xe = forward->segment_end_state(s.k);
  ForwardPoint x;
  x.t = t;
  x.q = q;
  x.v = v;
  x.lambda = xe.lambda;
  const int piece = at_end ? s.last_piece() : s.PieceAt(std::nextafter(t, -INFINITY));
  if (!at_end) {
    Eigen::VectorXd uu;
    control->Eval(t, piece, &uu, nullptr);
    x.lambda = adjoint.ForwardLambda(q, v, xe.lambda, uu);
  }
  control->Eval(t, piece, &x.u, &x.u_dot);
  const int nq = adjoint.nq();
  try {
    if (h_q) {
      const Eigen::VectorXd m_av =
          adjoint.model().mass_diagonal().cwiseProduct(a_plus.segment(nq, nq));
      projector.Terminal(x, *h_q - a_plus.segment(0, nq), *h_v - m_av, options.terminal, start);
    } else {
      projector.Breakpoint(x, a_plus, options.breakpoints, start);
    }
  } catch (const std::exception& e) {
    return std::string("projection of the adjoint: ") + e.what();
  }
  if (!start->a.allFinite()) return "the projected adjoint is not finite";
  *scale = std::max(*scale, start->a.segment(0, 2 * nq).lpNorm<Eigen::Infinity>());
  result->max_projection_residual = std::max(
      {result->max_projection_residual, start->position_residual, start->velocity_residual});
  cache_valid = false;  // the projection moved the AdjointDae's forward point
  return "";
}

AdjointResult AdjointSolver::SolveFromPoints(const ParameterizedControl& u,
                                             std::vector<PointJump> points,
                                             Eigen::VectorXd* gradient) {
  Impl& m = *impl_;
  AdjointResult result;
  const int nq = m.adjoint.nq();
  const dae::ForwardIntegrator& fwd = *m.forward;
  const int nseg = fwd.num_segments();
  m.BeginSolve(u);
  *gradient = Eigen::VectorXd::Zero(m.param.num_parameters());
  if (nseg < 1) return m.Failure(&result, 0, "no recorded forward solution");
  points.erase(std::remove_if(points.begin(), points.end(),
                              [](const PointJump& p) { return p.segment < 0; }),
               points.end());
  bool valid = m.cost.running_terms().empty() && m.cost.general_terms().empty() &&
               !m.sensitivities() && !m.options.quadrature_error_control;
  for (const PointJump& p : points)
    valid = valid && p.segment < nseg && p.t > fwd.segment_begin(p.segment) &&
            p.t <= fwd.segment_end(p.segment) && p.q.size() == nq && p.v.size() == nq &&
            p.h_q.size() == nq && p.h_v.size() == nq;
  if (!valid)
    return m.Failure(&result, 0,
                     "a sum of point functionals' adjoint needs a cost without running terms, no "
                     "sensitivities, the Gauss-Legendre gradient integral, vectors of size nq "
                     "and every start time in its segment");
  const double eps = 1e-12 * std::max({1.0, std::abs(fwd.segment_begin(0)),
                                       std::abs(fwd.segment_end(nseg - 1))});
  int bad_segment = 0;
  const std::string mismatch = m.CheckRecording(eps, &bad_segment);
  if (!mismatch.empty()) return m.Failure(&result, bad_segment, mismatch);
  m.BeginOutputs({}, nullptr);
  if (points.empty()) return result;
  std::stable_sort(points.begin(), points.end(),
                   [](const PointJump& a, const PointJump& b) { return a.t > b.t; });
  Eigen::VectorXd a_plus = Eigen::VectorXd::Zero(m.adjoint.size());
  double scale = 1.0;
  size_t next = 0;  // the latest point not yet added
  const std::vector<double> no_outputs;
  int no_out = -1;
  for (int k = points[0].segment; k >= 0; --k) {
    Impl::Segment* s = m.segments[k].get();
    m.SetUpSegment(s);
    const double tb = fwd.segment_begin(k);
    double te = next == 0 ? points[0].t : fwd.segment_end(k);
    bool first_window = true;
    // Windows (lo, te] between the segment's points, latest first.
    for (;;) {
      Eigen::VectorXd h_q = Eigen::VectorXd::Zero(nq), h_v = Eigen::VectorXd::Zero(nq);
      const PointJump* at = nullptr;
      for (; next < points.size() && points[next].segment == k && points[next].t >= te - eps;
           ++next) {
        h_q += points[next].h_q;
        h_v += points[next].h_v;
        at = &points[next];
      }
      const bool at_end = first_window && te >= fwd.segment_end(k) - eps;
      const dae::ConsistentState& xe = fwd.segment_end_state(k);
      const double lo =
          next < points.size() && points[next].segment == k ? points[next].t : tb;
      ProjectedAdjoint start;
      std::string error = m.JumpStart(*s, te, at_end, at_end ? xe.q : at->q,
                                      at_end ? xe.v : at->v, a_plus, at ? &h_q : nullptr,
                                      at ? &h_v : nullptr, &start, &scale, &result);
      const Impl::OutputWindow window{lo, te, first_window, eps};
      if (error.empty())
        error = m.IntegrateBackward(s, start, scale, window, no_outputs, nullptr, &no_out,
                                    &result);
      if (error.empty() && lo > tb) {  // a(lo+) from the step that passed lo
        void* bmem = IDAGetAdjIDABmem(s->mem, s->which);
        if (IDAGetDky(bmem, lo, 0, s->dky.get()) < 0) error = "IDAGetDky at a point";
        a_plus = dae::AsEigen(s->dky.get());
        gradient->segment(m.param.index(s->first_basis, 0), s->nquad) += s->gauss_sum;
      } else if (error.empty()) {
        error = m.AccumulateGradient(s, gradient, &a_plus);
      }
      if (!error.empty()) return m.Failure(&result, k, error);
      if (void* bmem = IDAGetAdjIDABmem(s->mem, s->which))
        result.stats.Add(dae::CollectStats(bmem));
      if (lo <= tb) break;
      te = lo;
      first_window = false;
    }
  }
  result.initial_adjoint = a_plus;
  return result;
}

AdjointResult AdjointSolver::Solve(const ParameterizedControl& u, Eigen::VectorXd* gradient,
                                   const std::vector<double>& output_times,
                                   AdjointTrajectory* trajectory) {
  return Solve(u, gradient, output_times, trajectory, -1, NAN);
}

AdjointResult AdjointSolver::Solve(const ParameterizedControl& u, Eigen::VectorXd* gradient,
                                   const std::vector<double>& output_times,
                                   AdjointTrajectory* trajectory, int last_segment,
                                   double t_start) {
  Impl& m = *impl_;
  AdjointResult result;
  m.BeginSolve(u);
  const dae::ForwardIntegrator& fwd = *m.forward;
  const int nseg = fwd.num_segments();
  *gradient = ControlTermsGradient(m.cost, m.param, u.coefficients());
  if (nseg < 1) return m.Failure(&result, 0, "no recorded forward solution");
  const int first_k = last_segment >= 0 ? last_segment : nseg - 1;
  const double t0 = fwd.segment_begin(0), tf = fwd.segment_end(nseg - 1);
  const double eps = 1e-12 * std::max({1.0, std::abs(t0), std::abs(tf)});
  int bad_segment = 0;
  const std::string mismatch = m.CheckRecording(eps, &bad_segment);
  if (!mismatch.empty()) return m.Failure(&result, bad_segment, mismatch);
  if (!m.cost.general_terms().empty() && m.options.quadrature_error_control)
    return m.Failure(&result, 0, "general running terms need the Gauss-Legendre gradient "
                                 "integral (quadrature_error_control off)");
  if (m.sensitivities() && m.options.quadrature_error_control)
    return m.Failure(&result, 0, "parameter and final-time sensitivities need the Gauss-Legendre "
                                 "gradient integral (quadrature_error_control off)");
  m.BeginOutputs(output_times, trajectory);

  int next_out = static_cast<int>(output_times.size()) - 1;  // outputs are visited backward
  Eigen::VectorXd a_plus;
  double scale = 1.0;
  ProjectedAdjoint start;
  for (int k = first_k; k >= 0; --k) {
    Impl::Segment* s = m.segments[k].get();
    m.SetUpSegment(s);
    // Outputs on this segment, latest first: (tb, te), plus te on the last segment and tb (the
    // right limit) on every segment.
    const double te = k == first_k && !std::isnan(t_start) ? t_start : fwd.segment_end(k);
    const Impl::OutputWindow window{fwd.segment_begin(k), te, k == first_k, eps};
    std::string error = m.ProjectAdjointStart(*s, window.last, a_plus, &start, &scale, &result);
    if (error.empty())
      error = m.IntegrateBackward(s, start, scale, window, output_times, trajectory, &next_out,
                                  &result);
    if (error.empty()) error = m.AccumulateGradient(s, gradient, &a_plus);
    if (!error.empty()) return m.Failure(&result, k, error);
    for (; trajectory && next_out >= 0; --next_out) {
      if (output_times[next_out] < window.tb - eps) break;
      m.RecordOutput(trajectory, next_out, a_plus, window.tb, s->first_piece);
    }
    if (void* bmem = IDAGetAdjIDABmem(s->mem, s->which)) result.stats.Add(dae::CollectStats(bmem));
  }
  if (!m.sensitivity_error.empty()) return m.Failure(&result, 0, m.sensitivity_error);
  if (!m.general_error.empty()) return m.Failure(&result, 0, m.general_error);
  result.initial_adjoint = a_plus;
  if (m.sensitivities()) {
    const int np = m.tangents ? static_cast<int>(m.tangents->size()) : 0;
    result.parameter_terms = m.sensitivity_total.head(np);
    if (m.time_scaling) result.time_scaling_integral = m.sensitivity_total[np];
  }
  return result;
}

}  // namespace ocp
