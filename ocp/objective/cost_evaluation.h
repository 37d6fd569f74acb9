// The cost of a control: the one rule behind every J dmoc reports (the optimiser's objective
// OcpObjective, the final solve of ocp::Solve, `dmoc simulate`, `dmoc check`, the benchmarks).
//
//     J = h(q(tf), v(tf)) + 1/2 integral_t0^tf r(q, v, lambda, u) dt [+ w_T (tf - t0)]
//
// (the last term: Problem::final_time_weight). h and g = r / 2 are the problem's CostFunctional (cost_terms.h: the terminal terms carry their
// own 1/2, CostFunctional::Running returns g). How it is computed:
//
//  - the initial state is the problem's (q0, v0) made consistent for u(t0)
//    (dae::ForwardIntegrator::MakeConsistent with the problem's held sets and
//    max_initial_correction);
//  - integral g dt is an IDAS quadrature of the forward solve (error-controlled with the forward
//    rtol and atol, started from 0 in every segment of the integration and summed), of g / S.
//    IDAS tests the quadrature's error with the forward atol as an absolute tolerance, so the
//    integral must be of order 1: with S = 1 an integral of size 1e3 (PD-2b's reaction forces)
//    forces first steps so small that the multipliers no longer converge; with S fixed at the
//    initial guess J loses relative accuracy as it falls (SM-1c: J0 = 91 -> J* = 4.1). S is
//    (tf - t0) times the mean of g at the initial state over the control's representative inputs
//    (CostControl::RepresentativeInputs): smooth in the control, of the size of the running
//    cost, floored at 1e-8 of the first scale this quadrature took (J -> 0: the integral then
//    needs no relative accuracy); where that mean is 0 or not finite, the first scale (or 1);
//  - lambda in r is the augmented system's lambda(q, v, u) (ocp/adjoint/augmented_system.h), the
//    multipliers the adjoint uses, not IDAS's: after a restart IDAS's first tiny steps leave its
//    lambda too rough for an error-controlled integral (index 3 fails to start at rtol
//    1e-8..1e-10 with it);
//  - h at the end state of the last segment (the left limit at tf).
//
// The same control, problem and integrator options give the same J, to the integrator's
// rounding, whichever command asks (tests/apps/cost_replay_test.cc: simulate reproduces a solve's
// J to 1e-9 relative).
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "dae/forward_integrator.h"
#include "dae/integrator_options.h"
#include "dae/trajectory.h"
#include "ocp/adjoint/augmented_system.h"
#include "ocp/problem/cost_control.h"
#include "ocp/problem/cost_terms.h"
#include "ocp/problem/problem.h"

namespace ocp {

// g / S for the forward integrator's quadrature (one component), with S as above.
class RunningCostQuadrature : public dae::QuadratureIntegrand {
 public:
  // cost must outlive this (it is read at every call, so a caller may assign a new functional).
  RunningCostQuadrature(const CostFunctional& cost, const dae::DescriptorModel& model);
  int size() const override { return 1; }
  void Eval(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
            const Eigen::VectorXd& lambda, const Eigen::VectorXd& u,
            Eigen::VectorXd* out) const override;

  // Sets S for a control with the given representative inputs (nu x K) from the consistent
  // initial state x0, over a horizon tf - t0. Returns S.
  double SetScale(const dae::ConsistentState& x0, const Eigen::MatrixXd& inputs, double horizon);
  double scale() const { return scale_; }
  // 1/2 integral r dt from a trajectory this quadrature was integrated into.
  double RunningCost(const dae::Trajectory& trajectory) const {
    return trajectory.quadratures.empty() ? 0.0 : scale_ * trajectory.quadratures[0];
  }
  // The first scale set (0 before), which floors every later one. A continuation stage hands it
  // to the next stage's fresh objective, so a stage that starts at a zero optimum (J ~ 0: SM-1a/b)
  // keeps the problem's scale instead of taking ~1e-24 there and resolving the rounding noise of
  // lambda^2.
  double first_scale() const { return first_scale_; }
  void set_first_scale(double scale) { first_scale_ = scale; }

 private:
  const CostFunctional& cost_;
  mutable AugmentedSystem augmented_;  // lambda(q, v, u) inside the integral
  AugmentedSystem scale_system_;       // lambda at the initial state for SetScale
  mutable Eigen::VectorXd lambda_;
  double scale_ = 0.0;
  double first_scale_ = 0.0;
};

// The outcome of one evaluation of J.
struct CostEvaluation {
  bool ok = false;
  std::string message;      // when !ok: why (inconsistent initial state, integration, non-finite J)
  bool integrated = false;  // the forward solve ran: trajectory.stats hold its work
  bool evaluated = false;   // it succeeded and J was computed (J may still be non-finite: !ok)
  dae::ConsistentState initial;
  double cost = 0.0;           // J
  double running_cost = 0.0;   // 1/2 integral r dt
  double terminal_cost = 0.0;  // h(q(tf), v(tf))
  double final_time_cost = 0.0;  // Problem::final_time_weight * (tf - t0), part of J
};

// J on an integrator the caller keeps (OcpObjective: the adjoint runs on its recording).
class CostEvaluator {
 public:
  // problem must be validated; problem, cost and forward must outlive this.
  CostEvaluator(const Problem& problem, const CostFunctional& cost,
                dae::ForwardIntegrator* forward);

  // J for the control u, the forward solution sampled on `times` into *trajectory. With
  // record_for_adjoint the forward solve keeps its checkpoints (u must then stay alive until the
  // backward pass is done). Never throws for the control's or the state's trouble: an initial
  // state that cannot be made consistent is reported (ok = false, integrated = false).
  CostEvaluation Evaluate(const CostControl& u, const std::vector<double>& times,
                          dae::Trajectory* trajectory, bool record_for_adjoint);

  RunningCostQuadrature& running_quadrature() { return running_; }
  const RunningCostQuadrature& running_quadrature() const { return running_; }

 private:
  const Problem& problem_;
  const CostFunctional& cost_;
  dae::ForwardIntegrator* forward_;
  RunningCostQuadrature running_;
};

// J for the control u with a fresh integrator of the given options: what `dmoc simulate` and
// the benchmarks report. The forward solve records for the adjoint, as the final evaluation of
// ocp::Solve does: recording factors every Newton matrix afresh (dae/klu_adapter.h), so the
// steps, and J, are those of the solve for the same control, not a function of the
// integrator's history. The forward solution on `times` goes to *trajectory (may be null).
// Throws common::InputError for an invalid problem (Problem::Validate).
CostEvaluation EvaluateCost(const Problem& problem, const dae::IntegratorOptions& integrator,
                            const CostControl& u, const std::vector<double>& times,
                            dae::Trajectory* trajectory);

}  // namespace ocp
