#include "ocp/objective/cost_evaluation.h"

#include <algorithm>
#include <cmath>

#include "common/input_error.h"

namespace ocp {

RunningCostQuadrature::RunningCostQuadrature(const CostFunctional& cost,
                                             const dae::DescriptorModel& model)
    : cost_(cost), augmented_(model), scale_system_(model) {}

void RunningCostQuadrature::Eval(double, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                                 const Eigen::VectorXd& lambda, const Eigen::VectorXd& u,
                                 Eigen::VectorXd* out) const {
  out->resize(1);
  if (cost_.depends_on_lambda()) {
    augmented_.Solve(q, v, u, &lambda_, nullptr);
    (*out)[0] = cost_.Running(q, v, lambda_, u) / scale_;
  } else {
    (*out)[0] = cost_.Running(q, v, lambda, u) / scale_;
  }
}

double RunningCostQuadrature::SetScale(const dae::ConsistentState& x0,
                                       const Eigen::MatrixXd& inputs, double horizon) {
  const Eigen::Index count = inputs.cols();
  double sum = 0.0;
  Eigen::VectorXd lambda = x0.lambda;
  for (Eigen::Index k = 0; k < count; ++k) {
    const Eigen::VectorXd u = inputs.col(k);
    if (cost_.depends_on_lambda()) scale_system_.Solve(x0.q, x0.v, u, &lambda, nullptr);
    sum += cost_.Running(x0.q, x0.v, lambda, u);
  }
  double s = horizon * sum / static_cast<double>(count);
  // g = 0 at the initial state says nothing about g later (tracking terms, u = 0): then the
  // first scale, or 1.
  if (!(s > 0.0) || !std::isfinite(s)) s = first_scale_ > 0.0 ? first_scale_ : 1.0;
  if (first_scale_ == 0.0) first_scale_ = s;
  scale_ = std::max(s, 1e-8 * first_scale_);
  return scale_;
}

CostEvaluator::CostEvaluator(const Problem& problem, const CostFunctional& cost,
                             dae::ForwardIntegrator* forward)
    : problem_(problem), cost_(cost), forward_(forward), running_(cost, *problem.model) {}

CostEvaluation CostEvaluator::Evaluate(const CostControl& u, const std::vector<double>& times,
                                       dae::Trajectory* trajectory, bool record_for_adjoint) {
  CostEvaluation e;
  dae::IntegrationResult fr;
  try {
    e.initial = forward_->MakeConsistent(problem_.t0, problem_.InitialPositions(),
                                         problem_.InitialVelocities(), u, problem_.held_q,
                                         problem_.held_v, problem_.max_initial_correction);
    running_.SetScale(e.initial, u.RepresentativeInputs(), problem_.tf - problem_.t0);
    fr = forward_->Solve(e.initial, problem_.tf, u, times, &running_, trajectory,
                         record_for_adjoint);
  } catch (const common::InputError& e_input) {
    // The initial state is the problem's, so this is an input error, but an evaluation must not
    // throw for numerical trouble: report it.
    e.message = e_input.what();
    return e;
  }
  e.integrated = true;
  if (fr.status != dae::IntegrationStatus::kSuccess) {
    e.message = fr.message;
    return e;
  }
  const dae::ConsistentState& xf = forward_->segment_end_state(forward_->num_segments() - 1);
  e.terminal_cost = cost_.Terminal(xf.q, xf.v);
  e.running_cost = running_.RunningCost(*trajectory);
  e.final_time_cost = problem_.final_time_weight * (problem_.tf - problem_.t0);
  e.cost = e.terminal_cost + e.running_cost + e.final_time_cost;
  e.evaluated = true;
  if (!std::isfinite(e.cost)) {
    e.message = "the cost is not finite (J = " + std::to_string(e.cost) + ")";
    return e;
  }
  e.ok = true;
  return e;
}

CostEvaluation EvaluateCost(const Problem& problem, const dae::IntegratorOptions& integrator,
                            const CostControl& u, const std::vector<double>& times,
                            dae::Trajectory* trajectory) {
  problem.Validate();
  const CostFunctional cost = problem.MakeCost();
  dae::ForwardIntegrator forward(*problem.model, integrator);
  CostEvaluator evaluator(problem, cost, &forward);
  dae::Trajectory local;
  // Recorded as the solve's final evaluation is (its gradient needs the recording): a recording
  // factors every Newton matrix afresh (dae/klu_adapter.h), so its steps, and J, do not depend
  // on what the integrator solved before.
  return evaluator.Evaluate(u, times, trajectory ? trajectory : &local,
                            /*record_for_adjoint=*/true);
}

}  // namespace ocp
