#include "ocp/solver_summary.h"

#include <cstdarg>
#include <cstdio>
#include <string>

namespace ocp {

const char* TerminationTypeName(TerminationType type) {
  switch (type) {
    case TerminationType::kConverged:
      return "CONVERGENCE";
    case TerminationType::kNoConvergence:
      return "NO_CONVERGENCE";
    case TerminationType::kLineSearchFailure:
      return "LINE_SEARCH_FAILURE";
    case TerminationType::kEvaluationFailure:
      return "EVALUATION_FAILURE";
    case TerminationType::kTimeLimit:
      return "TIME_LIMIT";
    case TerminationType::kNoProgress:
      return "NO_PROGRESS";
    case TerminationType::kInfeasible:
      return "INFEASIBLE";
    case TerminationType::kInterrupted:
      return "INTERRUPTED";
  }
  return "UNKNOWN";
}

namespace {

std::string Printf(const char* format, ...) __attribute__((format(printf, 1, 2)));

std::string Printf(const char* format, ...) {
  va_list args;
  va_start(args, format);
  va_list copy;
  va_copy(copy, args);
  const int n = std::vsnprintf(nullptr, 0, format, copy);
  va_end(copy);
  std::string out(n > 0 ? n : 0, '\0');
  if (n > 0) std::vsnprintf(&out[0], n + 1, format, args);
  va_end(args);
  return out;
}

const char* MethodLabel(Method method) {
  switch (method) {
    case Method::kLbfgs:
      return "L-BFGS (projected)";
    case Method::kSweep:
      return "Forward-backward sweep";
    case Method::kNewtonCg:
      return "Newton-CG (trust region)";
    case Method::kIpopt:
      return "IPOPT (limited-memory Hessian)";
    case Method::kGradientProjection:
      return "Gradient projection (active set)";
  }
  return "unknown";
}

// Header and line share these widths so the columns line up.
constexpr const char* kHeaderFormat = "%4s %13s %11s %11s %10s %10s %6s %6s %10s";
constexpr const char* kLineFormat = "%4d %13.6e %11.3e %11.3e %10.3e %10.3e %6ld %6ld %10.3e";

}  // namespace

std::string FormatIterationHeader() {
  return Printf(kHeaderFormat, "iter", "cost", "cost_change", "|gradient|", "|step|", "alpha",
                "fwd", "bwd", "time");
}

std::string FormatIterationLine(const IterationRecord& r) {
  return Printf(kLineFormat, r.iteration, r.cost, r.cost_change, r.gradient_norm, r.step_norm,
                r.step_size, r.forward_solves, r.backward_solves, r.cumulative_time_seconds);
}

void PrintIterationLine(const IterationRecord& record) {
  if (record.iteration == 0) std::printf("%s\n", FormatIterationHeader().c_str());
  std::printf("%s\n", FormatIterationLine(record).c_str());
  std::fflush(stdout);
}

bool SolverSummary::IsSolutionUsable() const {
  // Only a failed evaluation of the initial point leaves no accepted point behind.
  return !iterations.empty();
}

std::string SolverSummary::BriefReport() const {
  return Printf(
      "dmoc %s: %s, iterations: %d, initial cost: %.6e, final cost: %.6e, |gradient|: %.3e, "
      "evaluations: %ld (fwd %ld, bwd %ld), time: %.3f s",
      MethodName(method), TerminationTypeName(termination_type), num_iterations, initial_cost,
      final_cost, final_gradient_norm, num_evaluations, forward_solves, backward_solves,
      total_time_seconds);
}

std::string SolverSummary::FullReport() const {
  std::string s;
  s += "\nSolver Summary (dmoc ocp::Minimize)\n\n";
  s += Printf("%-32s %s\n", "Minimizer", MethodLabel(method));
  s += Printf("%-32s %d\n", "Parameters", num_parameters);
  s += Printf("%-32s %s\n", "Bounds", bounded ? "yes" : "none");
  s += "\n" + FormatIterationHeader() + "\n";
  for (const IterationRecord& r : iterations) s += FormatIterationLine(r) + "\n";
  s += "\nCost:\n";
  s += Printf("%-32s %.6e\n", "Initial", initial_cost);
  s += Printf("%-32s %.6e\n", "Final", final_cost);
  s += Printf("%-32s %.6e\n", "Change", initial_cost - final_cost);
  s += "\nStationarity ||G^-1 g||_G:\n";
  s += Printf("%-32s %.3e\n", "Initial", initial_gradient_norm);
  s += Printf("%-32s %.3e\n", "Final", final_gradient_norm);
  s += Printf("%-32s %.3e\n", "Final / max(1, |J|)", final_relative_gradient_norm);
  s += "\n";
  s += Printf("%-32s %d\n", "Minimizer iterations", num_iterations);
  s += Printf("%-32s %ld\n", "Evaluations", num_evaluations);
  s += Printf("%-32s %ld\n", "  with gradient", num_gradient_evaluations);
  s += Printf("%-32s %ld\n", "  failed", num_failed_evaluations);
  if (method == Method::kNewtonCg) {
    s += Printf("%-32s %ld\n", "Hessian-vector products", num_hessian_vector_products);
    s += Printf("%-32s %ld\n", "CG iterations", num_cg_iterations);
  }
  s += Printf("%-32s %ld\n", "Forward solves", forward_solves);
  s += Printf("%-32s %ld\n", "Backward solves", backward_solves);
  s += "\nTime (in seconds):\n";
  s += Printf("%-32s %.4f\n", "Evaluations", evaluation_time_seconds);
  s += Printf("%-32s %.4f\n", "Minimizer overhead", total_time_seconds - evaluation_time_seconds);
  s += Printf("%-32s %.4f\n", "Total", total_time_seconds);
  s += Printf("\n%-32s %s (%s)\n", "Termination:", TerminationTypeName(termination_type),
              message.c_str());
  return s;
}

}  // namespace ocp
