// dmoc reference FILE: the minimal-coordinate reference solution (problems/reference/) of a
// problem whose file names a reference model, written like a solve's outputs so that
// `dmoc compare` can put the two side by side.
#include <cmath>

#include <fmt/format.h>

#include "apps/commands.h"
#include "apps/design_file.h"
#include "apps/model_builder.h"
#include "apps/outputs.h"
#include "apps/reference_collocation_builder.h"
#include "apps/reference_core.h"
#include "apps/run_outputs.h"
#include "common/input_error.h"


namespace apps {

int RunReference(const RunOptions& options) {
  if (IsDesignFile(options.file)) return RunDesignReference(options);
  const LoadedProblem p = LoadProblem(options.file, options.overrides);
  const FigureOptions figures =
      MakeFigureOptions(options.plot, options.plot_format, options.plot_columns, *p.model);
  CheckReferenceRepresentable(p);  // refuses what the reference cannot represent, before any output
  const std::string dir = OutputDirectory(options.out, p, "-reference");
  PrepareOutputDirectory(dir);  // before the reference solve (minutes on the chains)
  const ReferenceOutcome ref = SolveReferenceLoaded(p, !options.quiet);
  if (!ref.ok) {
    fmt::print(stderr, "error: {}: the reference solve did not converge: {}\n", p.spec.file,
               ref.error);
    return kExitNumericalFailure;
  }
  const SimulationResult& sim = ref.simulation;
  const RunInfo& info = ref.info;
  const std::vector<std::string> files = WriteRunOutputs(dir, p, sim, info, figures);
  fmt::print("{}: reference J = {:.12g} (running {:.8g}, terminal {:.8g}), {} {}iterations, "
             "{:.2f} s\n  {}\n",
             p.spec.name, sim.cost, sim.running_cost, sim.terminal_cost, info.iterations,
             NeedsCollocationReference(p.spec) ? "IPOPT " : "Newton ",
             info.wall_seconds, info.message);
  if (std::isfinite(info.tf)) fmt::print("  tf = {:.10g}\n", info.tf);
  for (const auto& [name, value] : info.variables) fmt::print("  {} = {:.10g}\n", name, value);
  for (const ocp::ConstraintReport& c : info.constraints)
    fmt::print("  constraint {} ({}): {:.10g}, multiplier {:.8g}\n", c.name, c.kind, c.value,
               c.multiplier);
  for (const std::string& f : files) fmt::print("  wrote {}\n", f);
  return kExitOk;
}

}  // namespace apps
