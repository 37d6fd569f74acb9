#include "apps/reference_core.h"

#include "apps/model_builder.h"
#include "apps/reference_builder.h"
#include "apps/reference_collocation_builder.h"
#include "problems/reference/solve_reference.h"

namespace apps {

void CheckReferenceRepresentable(const LoadedProblem& p) {
  if (NeedsCollocationReference(p.spec)) {
    BuildCollocationCase(p);
  } else {
    BuildReferenceProblem(p);
  }
}

ReferenceOutcome SolveReferenceLoaded(const LoadedProblem& p, bool verbose) {
  if (NeedsCollocationReference(p.spec)) return SolveCollocationReferenceLoaded(p, verbose);
  const problems::ReferenceProblem rp = BuildReferenceProblem(p);
  problems::ReferenceOptions ro;
  ro.output_times = OutputTimes(p);
  ro.verbose = verbose;
  if (p.spec.reference_shooting_intervals > 0)
    ro.shooting.intervals = p.spec.reference_shooting_intervals;
  ro.continuation = p.spec.reference_continuation;
  const problems::ReferenceSolution ref = WithFile(p.spec.file, [&]() {
    return problems::SolveReference(rp, ro);
  });
  ReferenceOutcome out;
  if (ref.status != problems::ReferenceStatus::kConverged) {
    out.error = ref.message;
    return out;
  }
  SimulationResult& sim = out.simulation;
  sim.ok = true;
  sim.trajectory.t = ref.t;
  sim.trajectory.u = ref.u;
  sim.trajectory.q = ref.q;
  sim.trajectory.v = ref.v;
  sim.trajectory.lambda = ref.lambda;
  sim.cost = ref.J;
  sim.running_cost = ref.J_running;
  sim.terminal_cost = ref.J_terminal;
  // How well the reference's descriptor quantities satisfy the descriptor constraints.
  dae::ModelData data = p.model->CreateData();
  sim.trajectory.phi_norm = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(ref.t.size()));
  for (size_t k = 0; k < ref.t.size(); ++k) {
    p.model->Calc(ref.q.col(k), ref.v.col(k), ref.u.col(k), &data);
    if (data.phi.size()) sim.trajectory.phi_norm[k] = data.phi.cwiseAbs().maxCoeff();
  }
  sim.max_constraint_violation = sim.trajectory.MaxConstraintViolation();
  sim.wall_seconds = ref.wall_seconds;
  RunInfo& info = out.info;
  info.command = "reference";
  info.converged = true;
  info.stop_reason = "CONVERGENCE";
  info.message = ref.BriefReport();
  info.iterations = ref.newton_iterations;
  info.wall_seconds = ref.wall_seconds;
  out.ok = true;
  return out;
}

}  // namespace apps
