#include <cmath>
#include <limits>
#include <string>

#include <cvodes/cvodes.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "common/input_error.h"
#include "problems/minimal/minimal_model.h"

namespace problems {
namespace {

struct SimulationData {
  const MinimalModel* model;
  const std::function<Eigen::VectorXd(double)>* u;
  Eigen::VectorXd x, dx;
};

int RhsCallback(realtype t, N_Vector y, N_Vector ydot, void* user_data) {
  auto* d = static_cast<SimulationData*>(user_data);
  const int n = d->model->nx();
  d->x = Eigen::Map<const Eigen::VectorXd>(N_VGetArrayPointer(y), n);
  d->model->Rhs(t, d->x, (*d->u)(t), &d->dx);
  if (!d->dx.allFinite()) return 1;  // recoverable: CVODE retries with a smaller step
  Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(ydot), n) = d->dx;
  return 0;
}

}  // namespace

MinimalSolution SimulateMinimal(const MinimalModel& m,
                                const std::function<Eigen::VectorXd(double)>& u,
                                const Eigen::VectorXd& x0, const std::vector<double>& times,
                                double rtol, double atol) {
  const int n = m.nx();
  if (x0.size() != n)
    throw common::InputError("SimulateMinimal",
                          "x0 has size " + std::to_string(x0.size()) + ", model nx = " +
                              std::to_string(n));
  if (times.empty()) throw common::InputError("SimulateMinimal", "times is empty");
  for (size_t k = 1; k < times.size(); ++k)
    if (!(times[k] >= times[k - 1]))
      throw common::InputError("SimulateMinimal", "times must be nondecreasing (entry " +
                                                   std::to_string(k) + ")");
  if (!(rtol > 0.0) || !(atol > 0.0))
    throw common::InputError("SimulateMinimal", "rtol and atol must be positive");

  MinimalSolution sol;
  sol.t = times;
  sol.x.setConstant(n, static_cast<Eigen::Index>(times.size()),
                    std::numeric_limits<double>::quiet_NaN());
  sol.x.col(0) = x0;

  SimulationData data{&m, &u, Eigen::VectorXd(n), Eigen::VectorXd(n)};
  SUNContext ctx = nullptr;
  SUNContext_Create(nullptr, &ctx);
  N_Vector y = N_VNew_Serial(n, ctx);
  Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(y), n) = x0;
  void* mem = CVodeCreate(CV_ADAMS, ctx);
  SUNMatrix a = SUNDenseMatrix(n, n, ctx);
  SUNLinearSolver ls = SUNLinSol_Dense(y, a, ctx);
  int flag = CVodeInit(mem, RhsCallback, times[0], y);
  if (flag == CV_SUCCESS) flag = CVodeSStolerances(mem, rtol, atol);
  if (flag == CV_SUCCESS) flag = CVodeSetUserData(mem, &data);
  if (flag == CV_SUCCESS) flag = CVodeSetLinearSolver(mem, ls, a);
  if (flag == CV_SUCCESS) flag = CVodeSetMaxNumSteps(mem, 1000000);
  if (flag == CV_SUCCESS) flag = CVodeSetMaxOrd(mem, 12);

  realtype t = times[0];
  for (size_t k = 1; k < times.size() && flag >= 0; ++k) {
    if (times[k] == times[0]) {
      sol.x.col(k) = x0;
      continue;
    }
    flag = CVode(mem, times[k], y, &t, CV_NORMAL);
    if (flag < 0) break;
    sol.x.col(k) = Eigen::Map<const Eigen::VectorXd>(N_VGetArrayPointer(y), n);
  }
  sol.ok = flag >= 0;
  long steps = 0;
  CVodeGetNumSteps(mem, &steps);
  sol.steps = steps;

  CVodeFree(&mem);
  SUNLinSolFree(ls);
  SUNMatDestroy(a);
  N_VDestroy(y);
  SUNContext_Free(&ctx);
  return sol;
}

}  // namespace problems
