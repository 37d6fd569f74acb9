// dmoc simulate FILE: one forward solve with the file's initial guess (or a control CSV).
#include <filesystem>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "apps/commands.h"
#include "apps/loaded_problem.h"
#include "apps/outputs.h"
#include "apps/run_outputs.h"
#include "apps/simulate_core.h"

namespace apps {

int RunSimulate(const RunOptions& options) {
  // A summary of a free-tf or co-design solve: its coefficients belong to its tf and variables.
  std::vector<std::string> overrides = options.overrides;
  if (!options.controls.empty() && IsJsonPath(options.controls) &&
      !std::filesystem::is_directory(options.controls)) {
    for (const std::string& o : DesignOverridesFromSummary(options.controls)) overrides.push_back(o);
  }
  const LoadedProblem p = LoadProblem(options.file, overrides);
  const FigureOptions figures =
      MakeFigureOptions(options.plot, options.plot_format, options.plot_columns, *p.model);
  // Its own default directory: a simulation never overwrites the solve's outputs.
  const std::string dir = OutputDirectory(options.out, p, "-simulate");
  PrepareOutputDirectory(dir);
  const auto control = ControlsFromPath(p, options.controls);
  const SimulationResult sim = Simulate(p, *control);
  if (!sim.ok) {
    fmt::print(stderr, "error: {}: integration failed: {}\n", p.spec.file, sim.message);
    return kExitNumericalFailure;
  }
  const RunInfo info = SimulationInfo(sim, options.controls);
  const std::vector<std::string> files = WriteRunOutputs(dir, p, sim, info, figures);
  fmt::print("{}: simulated [{}, {}] in {:.3f} s ({} steps): J = {:.10g} (running {:.6g}, "
             "terminal {:.6g}), max constraint violation {:.2g}\n",
             p.spec.name, p.spec.t0, p.spec.tf, sim.wall_seconds, sim.trajectory.stats.steps,
             sim.cost, sim.running_cost, sim.terminal_cost, sim.max_constraint_violation);
  for (const std::string& f : files) fmt::print("  wrote {}\n", f);
  return kExitOk;
}

}  // namespace apps
