#include "ocp/minimizers/minimize.h"

#include "common/input_error.h"
#include "ocp/minimizers/lbfgs.h"
#include "ocp/minimizers/newton_cg.h"
#include "ocp/minimizers/sweep.h"

namespace ocp {

void Minimize(const MinimizerOptions& options, Objective* objective, Eigen::VectorXd* c,
              SolverSummary* summary) {
  switch (options.method) {
    case Method::kLbfgs:
      MinimizeLbfgs(options, objective, c, summary);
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
  throw common::InputError("MinimizerOptions", error);
}

}  // namespace ocp
