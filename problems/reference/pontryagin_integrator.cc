#include "problems/reference/pontryagin_integrator.h"

#include <cmath>
#include <cstring>

#include <cvodes/cvodes.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

namespace problems {

struct PontryaginIntegrator::Impl {
  const PontryaginSystem* system = nullptr;
  int n = 0;  // 2 nx
  SUNContext ctx = nullptr;
  void* mem = nullptr;
  N_Vector y = nullptr, q = nullptr;
  N_Vector* ys = nullptr;
  SUNMatrix a = nullptr;
  SUNLinearSolver ls = nullptr;
  // The sensitivity right-hand side is called repeatedly at one y: keep its Jacobian.
  Eigen::VectorXd cached_y, scratch;
  Eigen::MatrixXd cached_jac;
  bool cache_valid = false;
  double divergence_bound = 1e8;
  long jacobian_evals = 0;

  const Eigen::MatrixXd& JacobianAt(const double* yv) {
    if (cache_valid && std::memcmp(cached_y.data(), yv, sizeof(double) * n) == 0) return cached_jac;
    cached_y = Eigen::Map<const Eigen::VectorXd>(yv, n);
    system->Jacobian(yv, scratch.data(), &cached_jac);
    cache_valid = true;
    ++jacobian_evals;
    return cached_jac;
  }

  static int Rhs(realtype, N_Vector y, N_Vector ydot, void* data) {
    auto* d = static_cast<Impl*>(data);
    const double* yv = N_VGetArrayPointer(y);
    double* out = N_VGetArrayPointer(ydot);
    // A trial node far from the extremal can make the Hamiltonian flow blow up: stop at once
    // (the shooting line search then takes a shorter step) instead of creeping to max_steps.
    for (int i = 0; i < d->n; ++i)
      if (!(std::abs(yv[i]) <= d->divergence_bound)) return -1;
    d->system->Rhs(yv, out);
    for (int i = 0; i < d->n; ++i)
      if (!std::isfinite(out[i])) return 1;  // recoverable: CVODES cuts the step
    return 0;
  }
  static int Jac(realtype, N_Vector y, N_Vector, SUNMatrix jm, void* data, N_Vector, N_Vector,
                 N_Vector) {
    auto* d = static_cast<Impl*>(data);
    const Eigen::MatrixXd& jac = d->JacobianAt(N_VGetArrayPointer(y));
    if (!jac.allFinite()) return 1;
    for (int j = 0; j < d->n; ++j)
      for (int i = 0; i < d->n; ++i) SM_ELEMENT_D(jm, i, j) = jac(i, j);
    return 0;
  }
  static int SensRhs(int ns, realtype, N_Vector y, N_Vector, N_Vector* ys, N_Vector* ysdot,
                     void* data, N_Vector, N_Vector) {
    auto* d = static_cast<Impl*>(data);
    const Eigen::MatrixXd& jac = d->JacobianAt(N_VGetArrayPointer(y));
    for (int k = 0; k < ns; ++k) {
      Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(ysdot[k]), d->n) =
          jac * Eigen::Map<const Eigen::VectorXd>(N_VGetArrayPointer(ys[k]), d->n);
    }
    return 0;
  }
  static int Quad(realtype, N_Vector y, N_Vector qdot, void* data) {
    auto* d = static_cast<Impl*>(data);
    NV_Ith_S(qdot, 0) = 0.5 * d->system->RunningCost(N_VGetArrayPointer(y));
    return std::isfinite(NV_Ith_S(qdot, 0)) ? 0 : 1;
  }
};

PontryaginIntegrator::PontryaginIntegrator(const PontryaginSystem& system,
                                           const PontryaginIntegratorOptions& options)
    : impl_(new Impl) {
  Impl& d = *impl_;
  d.system = &system;
  d.n = 2 * system.nx();
  d.scratch.resize(d.n);
  SUNContext_Create(nullptr, &d.ctx);
  d.y = N_VNew_Serial(d.n, d.ctx);
  N_VConst(0.0, d.y);
  d.q = N_VNew_Serial(1, d.ctx);
  N_VConst(0.0, d.q);
  d.ys = N_VCloneVectorArray(d.n, d.y);
  for (int k = 0; k < d.n; ++k) {
    N_VConst(0.0, d.ys[k]);
    NV_Ith_S(d.ys[k], k) = 1.0;
  }
  d.mem = CVodeCreate(options.adams ? CV_ADAMS : CV_BDF, d.ctx);
  CVodeInit(d.mem, Impl::Rhs, 0.0, d.y);
  CVodeSStolerances(d.mem, options.rtol, options.atol);
  CVodeSetUserData(d.mem, impl_);
  CVodeSetMaxNumSteps(d.mem, options.max_steps);
  CVodeSetMaxHnilWarns(d.mem, -1);
  // Failures of trial integrations are expected and reported as a status: keep stderr quiet.
  CVodeSetErrHandlerFn(d.mem, [](int, const char*, const char*, char*, void*) {}, nullptr);
  d.divergence_bound = options.divergence_bound;
  d.a = SUNDenseMatrix(d.n, d.n, d.ctx);
  d.ls = SUNLinSol_Dense(d.y, d.a, d.ctx);
  CVodeSetLinearSolver(d.mem, d.ls, d.a);
  CVodeSetJacFn(d.mem, Impl::Jac);
  CVodeQuadInit(d.mem, Impl::Quad, d.q);
  CVodeQuadSStolerances(d.mem, options.rtol, options.atol);
  CVodeSetQuadErrCon(d.mem, SUNTRUE);
  CVodeSensInit(d.mem, d.n, CV_STAGGERED, Impl::SensRhs, d.ys);
  CVodeSensEEtolerances(d.mem);
  CVodeSetSensErrCon(d.mem, options.sensitivity_error_control ? SUNTRUE : SUNFALSE);
}

PontryaginIntegrator::~PontryaginIntegrator() {
  Impl& d = *impl_;
  CVodeFree(&d.mem);
  SUNLinSolFree(d.ls);
  SUNMatDestroy(d.a);
  N_VDestroyVectorArray(d.ys, d.n);
  N_VDestroy(d.q);
  N_VDestroy(d.y);
  SUNContext_Free(&d.ctx);
  delete impl_;
}

bool PontryaginIntegrator::Integrate(double t0, double t1, const Eigen::VectorXd& y0,
                                     Eigen::VectorXd* y1, Eigen::MatrixXd* phi, double* quad,
                                     const std::vector<double>* sample_times,
                                     Eigen::MatrixXd* samples) {
  Impl& d = *impl_;
  const int n = d.n;
  Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(d.y), n) = y0;
  N_VConst(0.0, d.q);
  d.cache_valid = false;
  int flag = CVodeReInit(d.mem, t0, d.y);
  if (flag == CV_SUCCESS) flag = CVodeQuadReInit(d.mem, d.q);
  if (flag == CV_SUCCESS && phi) {
    for (int k = 0; k < n; ++k) {
      N_VConst(0.0, d.ys[k]);
      NV_Ith_S(d.ys[k], k) = 1.0;
    }
    flag = CVodeSensReInit(d.mem, CV_STAGGERED, d.ys);
  } else if (flag == CV_SUCCESS) {
    flag = CVodeSensToggleOff(d.mem);
  }
  if (flag == CV_SUCCESS) flag = CVodeSetStopTime(d.mem, t1);
  if (flag != CV_SUCCESS) return false;

  realtype t = t0;
  if (sample_times) {
    samples->resize(n, static_cast<Eigen::Index>(sample_times->size()));
    for (size_t k = 0; k < sample_times->size(); ++k) {
      const double ts = (*sample_times)[k];
      if (ts <= t0) {
        samples->col(k) = y0;
        continue;
      }
      if (ts > t) {
        flag = CVode(d.mem, ts, d.y, &t, CV_NORMAL);
        if (flag < 0) break;
        samples->col(k) = Eigen::Map<const Eigen::VectorXd>(N_VGetArrayPointer(d.y), n);
      } else {
        N_Vector dky = N_VClone(d.y);
        flag = CVodeGetDky(d.mem, ts, 0, dky);
        samples->col(k) = Eigen::Map<const Eigen::VectorXd>(N_VGetArrayPointer(dky), n);
        N_VDestroy(dky);
        if (flag < 0) break;
      }
    }
  }
  if (flag >= 0 && t < t1) flag = CVode(d.mem, t1, d.y, &t, CV_NORMAL);

  long steps = 0, nfe = 0;
  CVodeGetNumSteps(d.mem, &steps);
  CVodeGetNumRhsEvals(d.mem, &nfe);
  ++stats_.integrations;
  stats_.steps += steps;
  stats_.rhs_evals += nfe;
  stats_.jacobian_evals = d.jacobian_evals;
  if (flag < 0) return false;

  *y1 = Eigen::Map<const Eigen::VectorXd>(N_VGetArrayPointer(d.y), n);
  if (quad) {
    CVodeGetQuad(d.mem, &t, d.q);
    *quad = NV_Ith_S(d.q, 0);
  }
  if (phi) {
    CVodeGetSens(d.mem, &t, d.ys);
    phi->resize(n, n);
    for (int k = 0; k < n; ++k)
      phi->col(k) = Eigen::Map<const Eigen::VectorXd>(N_VGetArrayPointer(d.ys[k]), n);
  }
  return y1->allFinite();
}

}  // namespace problems
