// The optimal control problem as an ocp::Objective for the optimisers: c -> J(c), dJ/dc.
//
//     J(c) = h(q(tf), v(tf)) + 1/2 integral_t0^tf r dt
//
// one forward IDAS solve evaluating J by the rule of cost_evaluation.h and, for the gradient,
// one backward solve (adjoint_solver.h). The initial state is made consistent for
// every evaluation (lambda(t0) depends on u(t0)); the projection of (q0, v0) does not depend on c.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "dae/forward_integrator.h"
#include "dae/integrator_options.h"
#include "dae/trajectory.h"
#include "ocp/adjoint/adjoint_solver.h"
#include "ocp/objective/cost_evaluation.h"
#include "ocp/problem/control_parameterization.h"
#include "ocp/problem/cost_terms.h"
#include "ocp/objective/objective.h"
#include "ocp/problem/problem.h"
#include "ocp/thread_budget.h"

namespace ocp {

class OcpObjective : public Objective {
 public:
  // Validates the problem (throws common::InputError) and the options.
  OcpObjective(const Problem& problem, const dae::IntegratorOptions& integrator,
               const AdjointOptions& adjoint = AdjointOptions());
  ~OcpObjective() override;

  int num_parameters() const override;
  Eigen::VectorXd lower_bounds() const override;
  Eigen::VectorXd upper_bounds() const override;
  bool Evaluate(const Eigen::VectorXd& c, double* cost, Eigen::VectorXd* gradient,
                std::string* error) override;
  Eigen::VectorXd ApplyInverseGram(const Eigen::VectorXd& b) const override;
  // R by one backward solve per terminal residual, each the adjoint of h = x_k(tf) alone (its
  // gradient is the row d x_k(tf) / dc), or, where the residuals outnumber the terminal degrees
  // of freedom d (targets on every coordinate of a body: MP-3b 12 residuals, d = 4), one per
  // direction of the constraint manifold's tangent space (GaussNewtonFunctionals in the .cc),
  // all on one new forward recording at c made without the
  // running-cost quadrature: IDAS re-solves a backward problem on a recording whose
  // checkpoints carry an error-controlled quadrature only once; on a second pass its
  // re-integration of the last checkpoint interval overruns the interval's storage (a crash
  // inside IDASolveB; a recording without it serves any number of passes).
  // With a thread budget (set_thread_budget) the rows come in two halves on two recordings, the
  // second on a helper objective, on a borrowed thread when one is free (the .cc says why
  // always two).
  bool GaussNewton(const Eigen::VectorXd& c, GaussNewtonModel* model,
                   std::string* error) override;
  // On one new forward recording at c without the running-cost quadrature (so that it serves
  // several backward solves, as for GaussNewton): dJ/dc when cost_gradient is non-null, and the
  // gradients of terminal functionals g_k(q(tf), v(tf)), the rows of *jacobian, each by one
  // backward solve of the adjoint of the cost h = g_k alone (its terminal conditions projected
  // as the cost's). gradients(xf) returns (g_q, g_v) of every functional at the recording's end
  // state xf as the rows of a count x 2 nq matrix. False with *error when a solve failed.
  bool TerminalFunctionalGradients(
      const Eigen::VectorXd& c,
      const std::function<Eigen::MatrixXd(const dae::ConsistentState&)>& gradients,
      Eigen::VectorXd* cost_gradient, Eigen::MatrixXd* jacobian, std::string* error);
  // The backward solves of the last TerminalFunctionalGradients: the cost's is
  // last_adjoint_result(), the functionals' these (one per row, in order).
  const std::vector<AdjointResult>& last_functional_adjoints() const {
    return functional_adjoints_;
  }
  // Parameter sensitivities of the backward solves (AdjointSolver::set_sensitivities) on this
  // problem: the cost's solves with `tangents` (must outlive the objective, or be reset), a
  // terminal functional's with their WithoutCostTangent (the cost's weights and targets are not
  // the functional's). Null and false: none.
  void set_sensitivities(const std::vector<ProblemTangent>* tangents, bool time_scaling);
  // The adjoint of the Lagrangian J + sum_k nu_k g_k on output_times, on a new forward recording
  // at c without the running-cost quadrature: J's running terms, its terminal terms and the
  // terminal functionals (gradients(xf) as for TerminalFunctionalGradients) weighted by nu. The
  // free-final-time condition is read off it (hamiltonian.h). False with *error when a solve
  // failed.
  bool LagrangianAdjoint(
      const Eigen::VectorXd& c,
      const std::function<Eigen::MatrixXd(const dae::ConsistentState&)>& gradients,
      const Eigen::VectorXd& nu, const std::vector<double>& output_times,
      AdjointTrajectory* adjoint, std::string* error);
  // A point functional's state part: h(q, v) at time t in forward segment `segment` (t in
  // (begin, end]), the forward state (q, v) there, with gradient (h_q, h_v); segment -1: at t0,
  // where the state does not depend on c.
  struct PointStart {
    int segment = -1;
    double t = 0.0;
    Eigen::VectorXd q, v, h_q, h_v;
  };
  // On the recording of the last TerminalFunctionalGradients (same c; it serves any number of
  // backward passes): row k of *jacobian = dh_k/dc through the state, by one backward solve
  // over [t0, t_k] (AdjointSolver::SolveFrom, with an empty cost swapped in); zero for
  // segment -1. False with *error when a solve failed.
  bool PointFunctionalGradients(const std::vector<PointStart>& points, Eigen::MatrixXd* jacobian,
                                std::string* error);
  // On the same recording: *gradient = d/dc sum_k h_k through the state, by ONE backward solve
  // with a jump at every point (AdjointSolver::SolveFromPoints; the points' h_q, h_v carry any
  // weights). False with *error when the solve failed.
  bool PointSumGradient(const std::vector<PointStart>& points, Eigen::VectorXd* gradient,
                        std::string* error);
  // With sensitivities set (set_sensitivities), the point and integral functionals' backward
  // solves carry them as the terminal functionals' do: the results of the last calls, one per
  // point (a default result for segment -1) or function.
  const std::vector<AdjointResult>& last_point_adjoints() const { return point_adjoints_; }
  const std::vector<AdjointResult>& last_integral_adjoints() const { return integral_adjoints_; }
  // On the same recording: row k of *jacobian = d/dc integral f_k dt, by one backward solve with
  // f_k as the only (general) running term. False with *error when a solve failed.
  bool IntegralFunctionalGradients(const std::vector<RunningFunction>& functions,
                                   Eigen::MatrixXd* jacobian, std::string* error);
  // Threads GaussNewton may borrow (ThreadBudget; not owned, may be null: none).
  void set_thread_budget(ThreadBudget* budget) { thread_budget_ = budget; }
  // To the forward integrator and the adjoint solver (their residual callbacks check it).
  void SetDeadline(std::chrono::steady_clock::time_point deadline) override;
  const EvaluationCounters& counters() const override { return counters_; }

  // Evaluate with outputs: the forward solution on `times` (and, when adjoint is non-null, the
  // adjoint and the stationarity residual there; needs gradient non-null too).
  bool Simulate(const Eigen::VectorXd& c, const std::vector<double>& times,
                dae::Trajectory* trajectory, double* cost, Eigen::VectorXd* gradient,
                AdjointTrajectory* adjoint, std::string* error);

  const Problem& problem() const { return problem_; }
  const ControlParameterization& parameterization() const { return param_; }
  const CostFunctional& cost() const { return cost_; }
  dae::ForwardIntegrator& integrator() { return *forward_; }
  AdjointSolver& adjoint_solver() { return *adjoint_; }

  // Of the last successful evaluation.
  double terminal_cost() const { return terminal_cost_; }
  double running_cost() const { return running_cost_; }
  double final_time_cost() const { return final_time_cost_; }
  // The consistent initial state of the last successful evaluation.
  const dae::ConsistentState& last_initial_state() const { return initial_; }
  const AdjointResult& last_adjoint_result() const { return last_adjoint_; }
  // Accumulated over all evaluations.
  const dae::IntegratorStats& forward_stats() const { return forward_stats_; }
  const dae::IntegratorStats& backward_stats() const { return backward_stats_; }
  double forward_seconds() const { return forward_seconds_; }
  double backward_seconds() const { return backward_seconds_; }

  // The running-cost scale taken at the first evaluation (0 before it), which floors every later
  // scale. A continuation stage hands it to the next stage's fresh objective, so a stage that
  // starts at a zero optimum (J ~ 0: SM-1a/b) keeps the problem's scale instead of taking ~1e-24
  // there and resolving the rounding noise of lambda^2 at great cost (docs/design.md §3.2).
  double first_running_cost_scale() const { return evaluator_->running_quadrature().first_scale(); }
  void set_first_running_cost_scale(double scale) {
    evaluator_->running_quadrature().set_first_scale(scale);
  }

 private:
  struct TerminalResidual {  // r = sqrt_weight (x_index(tf) - target)
    Variable variable;
    int index;
    double sqrt_weight;
  };
  // The rows' functionals h_k(x(tf)) = W_k . (q, v)(tf) and R = M S, S_k = dh_k / dc.
  struct RowFunctionals {
    Eigen::MatrixXd W;     // reduced: 2 nq x count, the tangent basis; else empty
    Eigen::MatrixXd M;     // residuals x count
    bool reduced = false;  // false: unit functionals, one per residual, M = diag(sqrt_weight)
  };
  struct GaussNewtonRows {
    Eigen::MatrixXd M;  // of all functionals
    Eigen::MatrixXd S;  // the gradients of this half's functionals, begin, begin + 1, ...
    int begin = 0;
    bool reduced = false;
    void AddTo(Eigen::MatrixXd* R) const;  // R += M(:, begin ..) S
  };
  void TakeWorkOf(OcpObjective* helper);
  // The recorded forward state at t inside segment `segment` as IDAS's backward solves see it
  // (the .cc); false when it cannot be read.
  bool RecordedState(int segment, double t, Eigen::VectorXd* q, Eigen::VectorXd* v);
  // Every start's (q, v) replaced by the recorded state at its t (false with *error if unreadable).
  bool RecordedStarts(std::vector<PointStart>* starts, std::string* error);
  RowFunctionals GaussNewtonFunctionals(const dae::ConsistentState& xf,
                                        const std::vector<TerminalResidual>& residuals) const;
  bool RecordWithoutCost(const Eigen::VectorXd& c, const char* what, std::string* error);
  std::vector<TerminalTerm> RowFunctional(const RowFunctionals& f,
                                          const std::vector<TerminalResidual>& residuals,
                                          const dae::ConsistentState& xf, int k) const;
  // On a new forward recording at c, the gradients of the functionals: all (half -1), the
  // first (0) or the second half (1).
  bool SolveGaussNewtonRows(const Eigen::VectorXd& c, const std::vector<TerminalResidual>& residuals,
                            int half, GaussNewtonRows* out, std::string* error);

  Problem problem_;
  ControlParameterization param_;
  CostFunctional cost_;
  AdjointOptions adjoint_options_;
  ThreadBudget* thread_budget_ = nullptr;
  std::unique_ptr<OcpObjective> row_helper_;  // the rows on a borrowed thread
  std::unique_ptr<dae::ForwardIntegrator> forward_;
  std::unique_ptr<CostEvaluator> evaluator_;  // J on forward_
  std::unique_ptr<AdjointSolver> adjoint_;
  // The control of the last forward solve: IDAS re-integrates the forward problem between
  // checkpoints during the backward solve, so it must stay alive until then.
  std::unique_ptr<ParameterizedControl> control_;
  EvaluationCounters counters_;
  std::vector<AdjointResult> functional_adjoints_, point_adjoints_, integral_adjoints_;
  std::vector<ProblemTangent> functional_tangents_;  // set_sensitivities: without the cost's parts
  const std::vector<ProblemTangent>* tangents_ = nullptr;
  bool time_scaling_ = false;
  double terminal_cost_ = 0.0, running_cost_ = 0.0, final_time_cost_ = 0.0;
  dae::ConsistentState initial_;
  AdjointResult last_adjoint_;
  dae::IntegratorStats forward_stats_, backward_stats_;
  double forward_seconds_ = 0.0, backward_seconds_ = 0.0;
};

}  // namespace ocp
