// `dmoc reference` on a file the collocation reference answers (reference_collocation_builder.h):
// the Radau IIA solve on half the mesh, warm-starting the solve on the full mesh, written as a
// run's outputs with the descriptor quantities of the minimal solution, each file constraint's
// value and multiplier in the solve's convention, and tf and the variables where free.
#include <cmath>
#include <memory>

#include <fmt/format.h>

#include "apps/model_builder.h"
#include "apps/reference_collocation_builder.h"
#include "apps/reference_core.h"
#include "problems/minimal/minimal_pendulum.h"
#include "problems/minimal/minimal_two_link_arm.h"
#include "problems/reference/collocation_reference.h"

namespace apps {
namespace {

// Mesh of the solve: reference.collocation_intervals, else 160 (320 with a path constraint,
// whose arc end is a kink of the control that a finer mesh resolves).
int Intervals(const ProblemSpec& s, const problems::CollocationCase& c) {
  if (s.reference_collocation_intervals > 0) return s.reference_collocation_intervals;
  return c.has_force_bound() ? 320 : 160;
}

std::unique_ptr<problems::MinimalModel> MinimalModelOf(const problems::CollocationCase& c) {
  if (c.family == problems::CollocationFamily::kPendulum)
    return std::make_unique<problems::MinimalPendulum>(c.pd.mass, c.pd.half_length, c.gravity);
  return std::make_unique<problems::MinimalTwoLinkArm>(c.mp.m1, c.mp.l1, c.mp.m2, c.mp.l2,
                                                       c.gravity);
}

// The file's constraints at the solution, multipliers as the solve reports them: nu with
// dJ*/d(bound) = -nu (the reference's nu is of the minimal quantity s, g = a s + b).
std::vector<ocp::ConstraintReport> ConstraintReports(const CollocationMapping& m,
                                                     const problems::CollocationResult& r) {
  std::vector<ocp::ConstraintReport> out;
  const Eigen::VectorXd x_end = r.node_x.col(r.node_x.cols() - 1);
  const double bound = m.problem.force_bound;
  for (const CollocationConstraintMap& c : m.constraints) {
    ocp::ConstraintReport rep;
    rep.name = c.name;
    rep.kind = c.kind;
    rep.lower = c.lower;
    rep.upper = c.upper;
    if (c.kind == "terminal") {
      rep.value = c.a * x_end[c.index] + c.b;
      rep.multiplier = r.terminal_multiplier[c.index] / c.a;
      rep.active = true;
    } else {
      rep.value = c.a * r.force_max + c.b;
      rep.multiplier = r.path_multiplier_integral / c.a;
      rep.active = r.force_max >= bound * (1.0 - 1e-6);
      rep.grid_points = static_cast<int>(r.path_t.size());  // the collocation points
    }
    out.push_back(rep);
  }
  return out;
}

void FillTrajectory(const LoadedProblem& p, const problems::CollocationCase& c,
                    const problems::CollocationResult& r, SimulationResult* sim) {
  const std::unique_ptr<problems::MinimalModel> model = MinimalModelOf(c);
  dae::Trajectory& tr = sim->trajectory;
  const Eigen::Index n = static_cast<Eigen::Index>(r.t.size());
  tr.t = r.t;
  tr.u = r.u;
  tr.lambda = r.lambda;
  tr.q.resize(model->nq(), n);
  tr.v.resize(model->nq(), n);
  tr.phi_norm = Eigen::VectorXd::Zero(n);
  dae::ModelData data = p.model->CreateData();
  for (Eigen::Index k = 0; k < n; ++k) {
    tr.q.col(k) = model->DescriptorPositions(r.x.col(k));
    tr.v.col(k) = model->DescriptorVelocities(r.x.col(k));
    p.model->Calc(tr.q.col(k), tr.v.col(k), tr.u.col(k), &data);
    if (data.phi.size()) tr.phi_norm[k] = data.phi.cwiseAbs().maxCoeff();
  }
  sim->max_constraint_violation = tr.MaxConstraintViolation();
}

}  // namespace

ReferenceOutcome SolveCollocationReferenceLoaded(const LoadedProblem& p, bool verbose) {
  const CollocationMapping m = BuildCollocationCase(p);
  problems::CollocationOptions o;
  o.output_points = static_cast<int>(OutputTimes(p).size());
  o.intervals = std::max(1, Intervals(p.spec, m.problem) / 2);
  const problems::CollocationResult coarse = problems::SolveCollocationReference(m.problem, o);
  if (verbose) fmt::print("collocation reference: {}\n", coarse.BriefReport());
  ReferenceOutcome out;
  if (!coarse.converged) {
    out.error = "IPOPT " + coarse.status + " on " + std::to_string(o.intervals) + " intervals";
    return out;
  }
  o.intervals = Intervals(p.spec, m.problem);
  o.warm_start = &coarse;
  const problems::CollocationResult r = problems::SolveCollocationReference(m.problem, o);
  if (verbose) fmt::print("collocation reference: {}\n", r.BriefReport());
  if (!r.converged) {
    out.error = "IPOPT " + r.status + " on " + std::to_string(o.intervals) + " intervals";
    return out;
  }
  SimulationResult& sim = out.simulation;
  sim.ok = true;
  FillTrajectory(p, m.problem, r, &sim);
  sim.cost = r.J;
  sim.running_cost = r.J_running;
  sim.terminal_cost = r.J_terminal;
  sim.wall_seconds = coarse.seconds + r.seconds;
  RunInfo& info = out.info;
  info.command = "reference";
  info.converged = true;
  info.stop_reason = "CONVERGENCE";
  info.message = "Radau IIA collocation (problems/reference/collocation_reference.h): " +
                 r.BriefReport();
  info.iterations = coarse.iterations + r.iterations;
  info.wall_seconds = sim.wall_seconds;
  info.constraints = ConstraintReports(m, r);
  if (p.spec.free_final_time) info.tf = r.tf;
  if (!m.stiffness_variable.empty()) info.variables.emplace_back(m.stiffness_variable, r.k);
  out.ok = true;
  return out;
}

}  // namespace apps
