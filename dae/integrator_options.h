#pragma once

#include <string>

namespace dae {

// Which first-order form of the equations of motion IDAS integrates (docs/design.md §2.1):
//  kIndex3: y = [q, v, lambda], F = [q' - v, M v' - Phi_q^T lambda - f, Phi]
//  kGGL:    y = [q, v, lambda, mu], F = [q' - v + Phi_q^T mu, M v' - Phi_q^T lambda - f, Phi,
//           Phi_q v] (Gear-Gupta-Leimkuhler stabilized index 2; mu = 0 on the exact solution)
enum class Formulation { kIndex3, kGGL };

const char* FormulationName(Formulation f);
bool ParseFormulation(const std::string& name, Formulation* f);  // "index3" | "ggl"

struct IntegratorOptions {
  // The default is the more accurate formulation (docs/benchmarks.md §2).
  Formulation formulation = Formulation::kGGL;
  double rtol = 1e-9;
  double atol = 1e-11;       // on q; velocities and multipliers get their own scaling
  long max_steps = 500000;   // per segment
  double initial_step = 0.0; // 0: chosen by the integrator
  int max_order = 5;

  // IDAS error weights, w_i = 1 / (rtol |y_i| + atol_i), atol_i = atol times these factors on
  // v and on lambda (and mu). The multipliers are never in the local error test (IDASetSuppressAlg)
  // but enter the Newton convergence test through w.
  double velocity_atol_factor = 1.0;
  double multiplier_atol_factor = 1.0;
  // GGL's mu is zero on the exact solution and moves q by h G^T mu per step, so its Newton
  // convergence weight takes the positions' scale: w = 1 / (0.01 rtol |q|_inf + atol_mu)
  // instead of 1 / atol_mu. With 1 / atol_mu = 1e11 (rtol |q| ~ 3e-8 for the 32 m chain) the
  // round-off of the Newton update (cond ~ N^2 / h^2) could not pass the test on the long chains
  // (IDA_CONV_FAIL, ChainTest.PerComponentMuWeightsFailOnSixtyFourLinks). mu is not in the local
  // error test; this only
  // decides when Newton has converged. (Doing the same for lambda, relative to |lambda|_inf, is
  // not needed and loses accuracy on small multipliers: the sliding masses' tie force.)
  bool mu_weights_from_positions = true;
  // Scale the weights of the higher-index components by the step: w_i *= (h / (tf - t0))^k,
  // k = 1 for the index-2 components (GGL: lambda, mu; index 3: v), k = 2 for index-3 lambda.
  // The classical scaling for BDF on higher-index DAEs (Hairer, Lubich, Roche 1989): the Newton
  // matrix is conditioned like 1/h^k in these components, so without it IDAS's small first
  // steps cannot converge at tight tolerances (docs/design.md §2.4, docs/benchmarks.md §2).
  bool scale_weights_by_step = true;
  // Whether the velocities enter the local error test. kAuto: yes, except index 3 without
  // scale_weights_by_step, whose unscaled velocities stall the first steps (docs/design.md §2.4).
  enum class VelocityErrorTest { kAuto, kInclude, kExclude };
  VelocityErrorTest velocity_error_test = VelocityErrorTest::kAuto;
  // IDAAdjInit: steps between adjoint checkpoints (record_for_adjoint). A segment with more
  // steps is integrated twice (IDAS re-integrates each checkpoint interval but the last during
  // the backward pass); IDAS stores checkpoint_steps + 1 points (y, y') per segment memory.
  int checkpoint_steps = 100;
  // Restart (new IDAS segment, order 1, re-projection) at every control breakpoint. When false,
  // breakpoints where the control says u is continuous (ControlFunction::IsContinuousAt) are
  // crossed without a restart and without stopping: IDAS keeps its step size, order and history,
  // steps may straddle the breakpoint, and the callbacks evaluate u on the piece containing
  // their time. (No stop there: IDAS's re-integration between adjoint checkpoints must
  // reproduce the forward steps and knows no stops but the segment end.) One integrator segment
  // then spans several control pieces (ForwardIntegrator::segment_breakpoints), and the
  // reported multipliers on it come from the augmented system at (q, v, u) (IDAS's lambda,
  // interpolated across a kink of lambda', is less accurate). Jumps of u always restart.
  // ocp::'s adjoint handles both (merged segments of any length: IDAS's re-integration between
  // checkpoints reproduces the recorded steps). The default keeps one segment per control
  // interval: with piecewise-linear control the backward solve across the nodes' kinks costs
  // more than the restarts save, and at very tight tolerances (rtol 1e-12) the kinks force steps
  // so small that the GGL Newton iteration no longer converges. For a control that is smooth at
  // its nodes (the cubic spline) crossing is far cheaper, at the price of a J that is noisier
  // in c (docs/design.md §2.3, docs/benchmarks.md §4; bench/forward_accuracy/forward_cost.md).
  bool restart_at_continuous_breakpoints = true;
  // The quadrature (QuadratureIntegrand) of each segment starts from the integral so far
  // instead of from 0, so IDAS's test rtol |Q| + atol applies to the whole integral rather than
  // to one segment's part of it (N times looser on N restarts): fewer steps, a less accurate J
  // (bench/forward_accuracy/forward_cost.md). Off by default: ocp::'s scaling of the running
  // cost (docs/design.md §3.2) and its gradient tests assume per-segment integrals.
  bool quadrature_across_segments = false;

  bool IsValid(std::string* error) const;
};

}  // namespace dae
