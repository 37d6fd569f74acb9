// The solver section of a problem file, read through the field tables (option_tables.h): the
// minimiser's, the continuation's and the transcription's keys at the top of `solver:`, the
// lifted transcription's (collocation_*) keys at the top of `solver:`, the integrator's under
// `solver.integrator`.
#include <string>

#include "apps/option_tables.h"
#include "apps/section_readers.h"

namespace apps {

void ReadSolverSection(const ProblemFileTop& top, ProblemSpec* spec) {
  if (!top.Has("solver")) return;
  const SpecNode node = top.At("solver");
  node.ExpectMap(SolverSectionKeys());
  ocp::SolverOptions& o = spec->solver.options;
  ReadFields<ocp::MinimizerOptions>(MinimizerFields(), node, &o);
  ReadFields<ocp::ContinuationOptions>(ContinuationFields(), node, &o);
  ReadFields<ocp::TranscriptionOptions>(TranscriptionFields(), node, &o);
  ReadFields<ocp::collocation::CollocationOptions>(CollocationFields(), node, &o.collocation);
  std::string error;
  if (node.Has("integrator")) {
    const SpecNode in = node.Get("integrator");
    in.ExpectMap(FieldKeys(IntegratorFields()));
    ReadFields(IntegratorFields(), in, &o.integrator);
    if (!o.integrator.IsValid(&error)) in.Fail(error);
  }
  // What one key alone cannot say (line_search_curvature above the sufficient decrease).
  if (!o.IsValid(&error)) node.Fail(error);
}

}  // namespace apps
