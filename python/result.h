// dmoc.Result: what one solve, simulation or reference produced, as the command line would
// write it (summary.json, trajectory.csv), kept in memory.
#pragma once

#include <pybind11/pybind11.h>

#include <memory>
#include <vector>

#include "apps/loaded_problem.h"
#include "apps/run_outputs.h"
#include "ocp/minimizers/iteration_record.h"

namespace dmoc_python {

struct Result {
  std::shared_ptr<const apps::LoadedProblem> loaded;
  apps::SimulationResult simulation;
  apps::RunInfo info;
  std::vector<ocp::IterationRecord> history;  // a solve's iteration log; empty otherwise
};

// One iteration record as a dict (the keys of Result.history).
pybind11::dict RecordDict(const ocp::IterationRecord& r);

void DefineResult(pybind11::module_& m);

}  // namespace dmoc_python
