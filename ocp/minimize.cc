#include "ocp/minimize.h"

#include "dae/input_error.h"
#include "ocp/lbfgsb.h"
#include "ocp/newton_cg.h"
#include "ocp/sweep_solver.h"

namespace ocp {

void Minimize(const SolverOptions& options, Objective* objective, Eigen::VectorXd* c,
              SolverSummary* summary) {
  switch (options.method) {
    case Method::kLbfgs:
      MinimizeLbfgsb(options, objective, c, summary);
      return;
    case Method::kSweep:
      MinimizeSweep(options, objective, c, summary);
      return;
    case Method::kNewtonCg:
      MinimizeNewtonCg(options, objective, c, summary);
      return;
  }
  std::string error;
  options.IsValid(&error);
  throw dae::InputError("SolverOptions", error);
}

}  // namespace ocp
