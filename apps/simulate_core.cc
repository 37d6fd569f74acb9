#include "apps/simulate_core.h"

namespace apps {

std::unique_ptr<ocp::CostControl> ControlsFromPath(const LoadedProblem& p,
                                                   const std::string& controls) {
  // A summary.json's coefficients replay that solve's control exactly (the cubic spline's
  // samples do not determine it).
  if (controls.empty()) return InitialGuessControl(p);
  if (IsJsonPath(controls)) return CoefficientControl(p, CoefficientsFromSummary(p, controls));
  return TabulatedControlFromCsv(p, controls);
}

RunInfo SimulationInfo(const SimulationResult& sim, const std::string& source) {
  RunInfo info;
  info.command = "simulate";
  info.converged = true;
  info.stop_reason = "SIMULATION";
  info.message = source.empty() ? "forward simulation with the initial guess"
                                : "forward simulation with the controls of " + source;
  info.forward_solves = 1;
  info.wall_seconds = sim.wall_seconds;
  return info;
}

}  // namespace apps
