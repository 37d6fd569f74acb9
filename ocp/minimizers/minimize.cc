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
    case Method::kIpopt:
    case Method::kGradientProjection:
      throw common::InputError("MinimizerOptions", std::string("method ") +
                                                       MethodName(options.method) +
                                                       " is a constrained minimiser: ocp::Solve "
                                                       "runs it through ocp/constrained_solve.h");
  }
  std::string error;
  options.IsValid(&error);
  throw common::InputError("MinimizerOptions", error);
}

}  // namespace ocp
