#include "ocp/collocation/collocation_constraints.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/format_number.h"
#include "dae/forward_integrator.h"
#include "ocp/adjoint/augmented_system.h"
#include "ocp/collocation/collocation_mesh.h"
#include "ocp/collocation/radau_iia.h"
#include "ocp/objective/point_functional.h"

namespace ocp {
namespace collocation {

namespace {

ConstraintReport Report(const std::string& name, const char* kind, double lower, double upper,
                        double value, double multiplier, double tolerance) {
  ConstraintReport r;
  r.name = name;
  r.kind = kind;
  r.lower = lower;
  r.upper = upper;
  r.value = value;
  r.multiplier = multiplier;
  r.active = lower == upper || std::abs(value - lower) <= tolerance ||
             std::abs(value - upper) <= tolerance;
  return r;
}

double At(const Eigen::VectorXd& v, size_t k) {
  return static_cast<Eigen::Index>(k) < v.size() ? v[k] : 0.0;
}

// The control simulated at t0 and every collocation point of the report's last mesh.
bool StagePoints(const SolverOptions& options, const Problem& problem, const Eigen::VectorXd& c,
                 const CollocationMesh& mesh, dae::Trajectory* x) {
  const ControlParameterization p = problem.MakeParameterization();
  const ParameterizedControl control(p, c);
  dae::ForwardIntegrator forward(*problem.model, options.integrator);
  const dae::ConsistentState x0 = forward.MakeConsistent(
      problem.t0, problem.InitialPositions(), problem.InitialVelocities(), control,
      problem.held_q, problem.held_v, problem.max_initial_correction);
  std::vector<double> times = mesh.StageTimes();
  times.insert(times.begin(), problem.t0);
  const dae::IntegrationResult r = forward.Solve(x0, problem.tf, control, times, nullptr, x);
  return r.status == dae::IntegrationStatus::kSuccess && x->t.size() == times.size();
}

}  // namespace

std::vector<ConstraintReport> ConstraintReports(const SolverOptions& options,
                                                const Problem& problem,
                                                const CollocationReport& report,
                                                const Eigen::VectorXd& c,
                                                const dae::Trajectory& outputs) {
  const double tol = options.constraint_tolerance, nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<ConstraintReport> out;
  const Eigen::Index last = static_cast<Eigen::Index>(outputs.t.size()) - 1;
  for (size_t k = 0; k < problem.terminal_constraints.size(); ++k) {
    const TerminalConstraint& g = problem.terminal_constraints[k];
    const double value =
        last >= 0 ? g.g(outputs.q.col(last), outputs.v.col(last), nullptr, nullptr) : nan;
    out.push_back(Report(g.name, "terminal", g.lower, g.upper, value,
                         At(report.terminal_multipliers, k), tol));
  }
  if (problem.path_constraints.empty() && problem.integral_constraints.empty()) return out;
  const CollocationMesh mesh(problem.MakeParameterization(), report.subintervals);
  dae::Trajectory x;
  const bool ok = StagePoints(options, problem, c, mesh, &x);
  AugmentedSystem augmented(*problem.model);
  for (size_t k = 0; k < problem.path_constraints.size(); ++k) {
    const PathConstraint& g = problem.path_constraints[k];
    const bool upper = std::isfinite(g.upper);
    double value = ok ? (upper ? -INFINITY : INFINITY) : nan;
    for (size_t i = 0; ok && i < x.t.size(); ++i) {
      const double v = EvaluatePointFunction(g.g, &augmented, x.t[i], x.q.col(i), x.v.col(i),
                                             x.u.col(i), nullptr);
      value = upper ? std::max(value, v) : std::min(value, v);
    }
    out.push_back(Report(g.name, "path", g.lower, g.upper, value, At(report.path_multipliers, k),
                         tol));
    out.back().grid_points = static_cast<int>(mesh.StageTimes().size()) + 1;
  }
  for (size_t k = 0; k < problem.integral_constraints.size(); ++k) {
    const IntegralConstraint& g = problem.integral_constraints[k];
    double value = ok ? 0.0 : nan;
    Eigen::VectorXd lambda;
    for (size_t i = 1; ok && i < x.t.size(); ++i) {
      const int s = static_cast<int>(i) - 1;
      augmented.Solve(x.q.col(i), x.v.col(i), x.u.col(i), &lambda, nullptr);
      value += mesh.interval(s / 3).h * Radau().b[s % 3] *
               g.g(x.q.col(i), x.v.col(i), lambda, x.u.col(i), nullptr, nullptr, nullptr, nullptr);
    }
    out.push_back(Report(g.name, "integral", g.lower, g.upper, value,
                         At(report.integral_multipliers, k), tol));
  }
  return out;
}

void ApplyConstraintVerdict(const SolverOptions& options, std::vector<ConstraintReport> reports,
                            SolverSummary* summary) {
  double violation = 0.0;
  for (const ConstraintReport& r : reports)
    violation = std::isfinite(r.value) ? std::max({violation, r.lower - r.value, r.value - r.upper})
                                       : INFINITY;
  summary->constraints = std::move(reports);
  summary->max_constraint_violation = violation;
  if (summary->termination_type == TerminationType::kConverged &&
      violation > options.constraint_tolerance) {
    summary->termination_type = TerminationType::kInfeasible;
    summary->message += "; the re-simulated control violates the constraints by " +
                        common::FormatShort(violation, 3) + " > constraint_tolerance " +
                        common::FormatShort(options.constraint_tolerance, 3) +
                        " (a finer mesh: collocation_subintervals or the refinement)";
  }
}

}  // namespace collocation
}  // namespace ocp
