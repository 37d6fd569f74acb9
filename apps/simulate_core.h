// One forward simulation of a loaded problem, shared by `dmoc simulate` and the Python module:
// the control it is given by path, and what summary.json says about the run.
#pragma once

#include <memory>
#include <string>

#include "apps/loaded_problem.h"
#include "apps/run_outputs.h"
#include "ocp/problem/cost_control.h"

namespace apps {

// `--controls`: empty, the file's initial guess; a solve's summary.json (any *.json), its exact
// coefficients; otherwise a CSV interpolated linearly (TabulatedControlFromCsv). Throws
// common::InputError naming the file that does not fit.
std::unique_ptr<ocp::CostControl> ControlsFromPath(const LoadedProblem& p,
                                                   const std::string& controls);

// The RunInfo of a successful simulation (command "simulate", stop_reason SIMULATION);
// `source` names the control in the message (empty: the initial guess).
RunInfo SimulationInfo(const SimulationResult& sim, const std::string& source);

}  // namespace apps
