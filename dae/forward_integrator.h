// Forward integration of the descriptor equations with SUNDIALS IDAS (variable-order,
// variable-step BDF), sparse analytic Newton matrix, KLU. Consistent initial values are computed
// by projecting (q0, v0) onto Phi = 0 and Phi_q v = 0 and solving the augmented system
// (Suh eq. 4.15) for q''(t0), lambda(t0). The integration restarts at control breakpoints (one
// IDAS memory per segment, see num_segments()); with record_for_adjoint each segment keeps its
// IDAS adjoint checkpoints (IDAAdjInit) so that ocp:: can integrate the adjoint backward on it.
#pragma once

#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <sundials/sundials_context.h>

#include "dae/control_function.h"
#include "dae/descriptor_model.h"
#include "dae/integrator_options.h"
#include "dae/trajectory.h"

namespace dae {

// An integrand integrated alongside the forward solution (IDAS quadrature, error-controlled):
// the running cost of an optimal control problem, for instance.
class QuadratureIntegrand {
 public:
  virtual ~QuadratureIntegrand() = default;
  virtual int size() const = 0;
  virtual void Eval(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                    const Eigen::VectorXd& lambda, const Eigen::VectorXd& u,
                    Eigen::VectorXd* out) const = 0;
};

// A consistent state at one time: q, v on the constraint manifold, v' = q'' and lambda from the
// augmented system (mu = 0 for GGL).
struct ConsistentState {
  double t = 0.0;
  Eigen::VectorXd q, v, a, lambda;
};

// kTimeLimit: the deadline (ForwardIntegrator::set_deadline) passed during the solve.
enum class IntegrationStatus { kSuccess, kFailure, kTimeLimit };

struct IntegrationResult {
  IntegrationStatus status = IntegrationStatus::kSuccess;
  std::string message;  // on failure: what IDAS said, at which time, which segment
};

class ForwardIntegrator {
 public:
  ForwardIntegrator(const DescriptorModel& model, const IntegratorOptions& options);
  ~ForwardIntegrator();
  ForwardIntegrator(const ForwardIntegrator&) = delete;
  ForwardIntegrator& operator=(const ForwardIntegrator&) = delete;

  // Projects (q0, v0) onto the position and velocity constraints (Gauss-Newton, minimal
  // M-weighted change; the coordinates listed in held_q and the velocities in held_v are kept
  // exactly as given) and solves the augmented system. Throws common::InputError naming the bodies and
  // joints involved when the state cannot be made consistent (projection diverges, or moves a
  // coordinate by more than `max_correction`, or the held set leaves the constraints unsolvable).
  ConsistentState MakeConsistent(double t, const Eigen::VectorXd& q0, const Eigen::VectorXd& v0,
                                 const ControlFunction& u, const std::vector<int>& held_q = {},
                                 const std::vector<int>& held_v = {},
                                 double max_correction = 1e-2) const;

  // Integrates from the consistent state x0 (x0.t = t0) to tf, restarting at u's breakpoints.
  // The output grid must lie in [t0, tf]; at a breakpoint the right-limit values are reported.
  // quadrature may be null. With record_for_adjoint, u and quadrature must stay alive until the
  // backward pass is done: IDAS re-integrates the forward problem between checkpoints.
  IntegrationResult Solve(const ConsistentState& x0, double tf, const ControlFunction& u,
                          const std::vector<double>& output_times,
                          const QuadratureIntegrand* quadrature, Trajectory* out,
                          bool record_for_adjoint = false);

  // A wall-clock deadline for Solve (and for IDAS's re-integrations of the recorded solution
  // during a backward pass): checked in the residual callback (one clock read per residual,
  // ~1e-2 of its cost), after it the residual fails and Solve returns kTimeLimit with "time
  // limit reached during the forward solve at t = ...". time_point::max(): none (the default).
  void set_deadline(std::chrono::steady_clock::time_point deadline);
  std::chrono::steady_clock::time_point deadline() const;

  // ---- access for the adjoint (valid after Solve with record_for_adjoint) ----
  const DescriptorModel& model() const;
  const IntegratorOptions& options() const;
  // A segment is the span between two restarts of IDAS (one IDAS memory, re-projected state at
  // its begin). With IntegratorOptions::restart_at_continuous_breakpoints (the default) every
  // control breakpoint is a restart, so segment k is control interval k. Without it, a segment
  // spans several control pieces: it restarts only where u jumps, and IDAS integrates straight
  // across the breakpoints listed by segment_breakpoints(k) (no stop, no re-projection; steps
  // may straddle them; a' and lambda' are continuous there only as far as u is). A backward
  // problem on such a segment sees the same: IDAS re-integrates the forward problem between
  // checkpoints with u evaluated on the piece containing each time; it has to handle the kinks
  // of its own integrands (the basis functions of the gradient) itself.
  int num_segments() const;
  double segment_begin(int k) const;
  double segment_end(int k) const;
  // Continuous breakpoints strictly inside segment k, increasing (empty with restarts at every
  // breakpoint). The pieces of u between them are segment_first_control_piece(k) + j.
  const std::vector<double>& segment_breakpoints(int k) const;
  // The control piece (ControlFunction::Eval's segment argument) on [segment_begin(k), first
  // breakpoint); piece + j after segment_breakpoints(k)[j - 1].
  int segment_first_control_piece(int k) const;
  void* segment_memory(int k);  // the IDAS memory holding segment k's checkpoints
  // The SUNDIALS context of those memories: vectors, matrices and solvers of a backward problem
  // on them must be created with it.
  SUNContext sun_context() const;
  // State at the ends of segment k as IDAS left it (left limit at the end, right at the begin).
  const ConsistentState& segment_begin_state(int k) const;
  const ConsistentState& segment_end_state(int k) const;
  // Layout of the IDAS vector y: q at 0, v at nq, lambda at 2 nq, mu (GGL only) at 2 nq + nlambda.
  int size() const;
  int offset_v() const;
  int offset_lambda() const;
  int offset_mu() const;  // -1 for kIndex3

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace dae
