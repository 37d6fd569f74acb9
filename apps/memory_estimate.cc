#include "apps/memory_estimate.h"

#include <cstdio>
#include <cstdlib>

namespace apps {
namespace {

constexpr double kDouble = sizeof(double);
// Per N_Vector beyond its data (its struct, content, ops table, malloc headers): 650 bytes a
// vector of 10 doubles measured (PD-2b, docs/limits.md).
constexpr double kVectorOverhead = 570.0;
constexpr double kSegmentOverhead = 40e3;  // IDAS memory, KLU objects, a backward problem
constexpr int kIdasWorkVectors = 25;       // IDAS's history (max_order + 1) and work vectors
constexpr int kTrajectoryCopies = 4;       // recorded forward, adjoint output, final, outputs
constexpr int kOptimizerVectors = 20;      // iterate, gradient, direction, bounds, trial points

struct Parts {
  double segments = 0.0, trajectories = 0.0, coefficients = 0.0;
  double total() const { return segments + trajectories + coefficients; }
};

Parts Estimate(const SolveSize& s) {
  const double n = 2.0 * s.nq + 2.0 * s.nlambda;  // GGL state: q, v, lambda, mu
  const double vector = n * kDouble + kVectorOverhead;
  const bool continuous_at_nodes = s.kind != ocp::ControlKind::kPiecewiseConstant;
  const bool restarts =
      !continuous_at_nodes || s.options.integrator.restart_at_continuous_breakpoints;
  const double segments = restarts ? s.intervals : 1.0;
  const double adjoint_points = 2.0 * (s.options.integrator.checkpoint_steps + 1.0);
  Parts p;
  p.segments = segments * ((kIdasWorkVectors + adjoint_points) * vector + kSegmentOverhead);
  const double outputs =
      s.kind == ocp::ControlKind::kCubicSpline ? 4.0 * s.intervals + 1.0 : s.intervals + 1.0;
  const double row = (1.0 + 3.0 * s.nq + 2.0 * s.nlambda + 2.0 * s.nu + 2.0) * kDouble;
  p.trajectories = kTrajectoryCopies * outputs * row;
  const double basis = s.kind == ocp::ControlKind::kPiecewiseConstant ? s.intervals
                       : s.kind == ocp::ControlKind::kPiecewiseLinear ? s.intervals + 1.0
                                                                       : s.intervals + 3.0;
  const double coefficients = basis * s.nu;
  const double vectors = kOptimizerVectors + 2.0 * s.options.lbfgs_memory;
  p.coefficients = coefficients * vectors * kDouble;
  return p;
}

}  // namespace

double EstimateSolveBytes(const SolveSize& size) { return Estimate(size).total(); }

double MemoryLimitBytes() {
  double gb = 8.0;
  if (const char* env = std::getenv("DMOC_MEMORY_LIMIT_GB")) {
    char* end = nullptr;
    const double value = std::strtod(env, &end);
    if (end != env && *end == '\0' && value > 0.0) gb = value;
  }
  return gb * 1024.0 * 1024.0 * 1024.0;
}

std::string FormatBytes(double bytes) {
  char text[64];
  if (bytes >= 1024.0 * 1024.0 * 1024.0) {
    std::snprintf(text, sizeof text, "%.3g GiB", bytes / (1024.0 * 1024.0 * 1024.0));
  } else {
    std::snprintf(text, sizeof text, "%.3g MiB", bytes / (1024.0 * 1024.0));
  }
  return text;
}

std::string MemoryRefusal(const SolveSize& size) {
  const Parts p = Estimate(size);
  const double limit = MemoryLimitBytes();
  if (p.total() <= limit) return "";
  const char* largest = p.segments >= p.trajectories && p.segments >= p.coefficients
                            ? "integrator segments and their adjoint checkpoints"
                        : p.trajectories >= p.coefficients ? "recorded trajectories"
                                                           : "control coefficients";
  return std::to_string(size.intervals) + " intervals need about " + FormatBytes(p.total()) +
         " for a solve (estimate, mostly " + largest + "), more than the limit of " +
         FormatBytes(limit) + " (set DMOC_MEMORY_LIMIT_GB to change it)";
}

}  // namespace apps
