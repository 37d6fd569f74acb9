// The backward (adjoint) integration with IDAS and the exact gradient of J with respect to the
// control coefficients (docs/design.md §4):
//
//     dJ/dc_k = integral (g_u - a_v^T B) phi_k dt
//
// after a forward dae::ForwardIntegrator::Solve(..., record_for_adjoint = true). The forward
// integration restarts at every control node by default, one IDAS memory per interval (with
// IntegratorOptions::restart_at_continuous_breakpoints = false a segment spans several pieces
// of a piecewise-linear control, GGL only, whose adjoint does not jump there; of a cubic-spline
// control for GGL and index 3, since no du/dt jumps). For each segment
// k = last..0 one backward problem lives on segment_memory(k) (IDACreateB once, then
// IDAReInitB / IDAQuadReInitB on later evaluations):
//   1. its final value at the segment end: at tf the consistent terminal conditions, at an
//      interior node the re-projection of the right-limit value a(t_b+) (adjoint_projector.h);
//   2. IDASolveB to the segment begin with the adjoint DAE of adjoint_dae.h (sparse KLU Newton
//      matrix assembled from the forward blocks, transposed), algebraic parts out of the error
//      test, tolerances like the forward's scaled by the adjoint's magnitude;
//   3. the integral of -a_v^T B phi_k for the coefficients active on the segment (1 basis
//      function per input for piecewise-constant controls, 2 for piecewise-linear, 4 for the
//      cubic spline): 4-point
//      Gauss-Legendre on every control piece (the integrand is smooth there), a_v from IDAS's
//      dense output of the backward solution (IDASolveB to the points: interpolation only).
//      With quadrature_error_control: IDAS's backward quadrature instead (fQB = -integrand
//      from the segment end, so IDAGetQuadB returns +integral).
// The part integral g_u phi_k dt is exact instead: the control terms are weighted squares,
// g_u = W (u - u_target), so it is W (G c - u_target G 1) with the Gram matrix G. (Integrated
// by IDAS, this polynomial, with an absolute tolerance and a zero start at every node, forces
// tiny order-1 steps where the adjoint itself is zero.)
// The first backward step after a restart is the fragile one: a failed segment is retried with
// other first steps (AdjointResult::attempts). Numerical trouble is reported in AdjointResult,
// never thrown.
#pragma once

#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "dae/control_function.h"
#include "dae/forward_integrator.h"
#include "dae/trajectory.h"
#include "ocp/problem/control_parameterization.h"
#include "ocp/problem/cost_terms.h"
#include "ocp/adjoint/adjoint_projector.h"
#include "ocp/problem/problem.h"
#include "ocp/problem/problem_tangent.h"

namespace ocp {

struct AdjointOptions {
  // Projections at tf and at the control nodes; kNone only to measure their effect.
  AdjointProjection terminal = AdjointProjection::kConsistent;
  AdjointProjection breakpoints = AdjointProjection::kConsistent;
  // Backward tolerances; <= 0: those of the forward integrator. The absolute tolerances are
  // multiplied by max(1, |a(tf)|_inf) so that they are relative to the adjoint's size.
  double rtol = 0.0;
  double atol = 0.0;
  // Integrate the gradient with IDAS's backward quadrature, in its error test. Off by default
  // (Gauss-Legendre per control piece from the dense output, 3, above): with an absolute
  // tolerance from a zero start at every node the error test forces tiny steps at order 1.
  bool quadrature_error_control = false;
};

// The adjoint on an output grid (for solutions and plots), right limits at nodes.
struct AdjointTrajectory {
  std::vector<double> t;
  Eigen::MatrixXd a;            // size() x nt, layout [a_q, a_v, a_lambda (, a_mu)]
  Eigen::MatrixXd stationarity; // nu x nt: g_u - B^T a_v (zero at an unconstrained optimum)
};

struct AdjointResult {
  bool ok = true;
  std::string message;
  dae::IntegratorStats stats;
  // Largest residual of the adjoint constraints after the terminal / breakpoint projections.
  double max_projection_residual = 0.0;
  // Backward solves started (one per segment, more when a first step had to be retried).
  int attempts = 0;
  // !ok because the deadline (set_deadline) passed: message "time limit reached during the
  // backward solve at t = ...".
  bool time_limit = false;
  // With sensitivities (AdjointSolver::set_sensitivities; docs/free-time-and-codesign.md §2, §3):
  // per tangent, integral (g_p + a^T F_p) dt + h_p(x(tf)) - sum over tf and the projected
  // breakpoints of (nu1^T G_p v + nu2^T Phi_p), everything of dJ/dp but the initial-state term
  // -(a_q(t0)^T dq0 + a_v(t0)^T M dv0), which needs the consistent state's tangent;
  Eigen::VectorXd parameter_terms;
  // integral (a_q^T v + a_v^T M v') dt, for the free final time;
  double time_scaling_integral = 0.0;
  // and a(t0), the adjoint at the begin of the first segment.
  Eigen::VectorXd initial_adjoint;
};

class AdjointSolver {
 public:
  // forward, cost and parameterization must outlive the solver. forward's formulation decides
  // the adjoint's.
  AdjointSolver(dae::ForwardIntegrator* forward, const CostFunctional& cost,
                const ControlParameterization& parameterization,
                const AdjointOptions& options = AdjointOptions());
  ~AdjointSolver();
  AdjointSolver(const AdjointSolver&) = delete;
  AdjointSolver& operator=(const AdjointSolver&) = delete;

  // dJ/dc for the control u (the parameterisation with coefficients c) of the last forward
  // solve, which must have been recorded for the adjoint and whose control object must still be
  // alive. output_times (optional, increasing in [t0, tf]) fills *trajectory.
  AdjointResult Solve(const ParameterizedControl& u, Eigen::VectorXd* gradient,
                      const std::vector<double>& output_times = {},
                      AdjointTrajectory* trajectory = nullptr);

  // The gradient of a point functional h(q(t_p), v(t_p)) with respect to c through the state:
  // the adjoint is zero after t_p, starts at t_p from the consistent terminal conditions of
  // (h_q, h_v) (projected as at tf, at the forward state (q, v) there) and is integrated over
  // segments segment .. 0, segment the one with t_p in (begin, end] (t_p may lie inside it: the
  // backward problem on its forward memory starts at t_p). The cost must have no running terms
  // (pass an empty one: its exact control-term integral covers the whole horizon); a direct
  // dependence of the functional on u(t_p) is the caller's (OcpObjective::
  // PointFunctionalGradients). With sensitivities set (their tangents without cost parts), the
  // result's parameter terms and time-scaling integral are those of [t0, t_p], the boundary
  // term taken at t_p.
  AdjointResult SolveFrom(const ParameterizedControl& u, int segment, double t_p,
                          const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                          const Eigen::VectorXd& h_q, const Eigen::VectorXd& h_v,
                          Eigen::VectorXd* gradient);

  // A sum of point functionals sum_j h_j(q(t_j), v(t_j)) through the state by ONE backward
  // solve: the adjoint is linear in the terminal data, so the sum's adjoint is the sum of the
  // points' adjoints (SolveFrom). It is zero after the latest t_j and jumps at every t_j:
  // a(t_j-) is the consistent projection (as at tf) of b_q = a_q(t_j+) - h_q, b_v = M a_v(t_j+)
  // - h_v, combined with the breakpoint conditions where t_j is a segment's end; inside a
  // segment the backward problem is re-initialised at t_j on the same forward memory, a(t_j+)
  // from IDAS's dense output of the step that passed t_j. A point's segment and state (q, v)
  // as for SolveFrom (several points may share a time: their h add); segment -1 (at t0)
  // contributes nothing. The same restrictions on the cost and sensitivities as SolveFrom,
  // and the Gauss-Legendre gradient integral (quadrature_error_control off).
  struct PointJump {
    int segment = -1;
    double t = 0.0;
    Eigen::VectorXd q, v, h_q, h_v;
  };
  AdjointResult SolveFromPoints(const ParameterizedControl& u, std::vector<PointJump> points,
                                Eigen::VectorXd* gradient);

  // A wall-clock deadline, checked in the backward residual callback (the forward
  // integrator's own deadline covers IDAS's re-integrations); time_point::max(): none.
  void set_deadline(std::chrono::steady_clock::time_point deadline);

  // Parameter sensitivities for the solves that follow: problem (whose model the forward
  // integrator integrates) and one tangent per parameter (both must outlive the solver, or be
  // reset); time_scaling also integrates AdjointResult::time_scaling_integral. The integrands
  // are integrated by the Gauss-Legendre rule of the gradient (3. above), the forward solution
  // at its points from IDAS's interpolation of the recording (IDAGetAdjY), lambda and v' from the
  // augmented system; not with quadrature_error_control. Null tangents and false: none.
  void set_sensitivities(const Problem* problem, const std::vector<ProblemTangent>* tangents,
                         bool time_scaling);

  const AdjointOptions& options() const;
  void set_options(const AdjointOptions& options);
  AdjointDae& dae();

 private:
  // Solve over segments last_segment .. 0 (-1: all), the first from t_start (NaN: its end).
  AdjointResult Solve(const ParameterizedControl& u, Eigen::VectorXd* gradient,
                      const std::vector<double>& output_times, AdjointTrajectory* trajectory,
                      int last_segment, double t_start);
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ocp
