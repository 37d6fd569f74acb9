#include "ocp/objective/parametric_objective.h"

#include <cmath>
#include <exception>

#include "common/input_error.h"
#include "dae/model_tangent.h"

namespace ocp {

ParametricObjective::ParametricObjective(const ProblemFamily* family, const DesignSpace& space,
                                         double fixed_tf,
                                         const dae::IntegratorOptions& integrator)
    : family_(family), space_(space), fixed_tf_(fixed_tf), integrator_(integrator) {
  const int nv = space_.num_variables();
  if (space_.lower.size() != nv || space_.upper.size() != nv || space_.scale.size() != nv ||
      static_cast<int>(space_.names.size()) != nv)
    throw common::InputError("design space", "the variables' sizes do not match");
  std::string error;
  const double tf = space_.free_final_time ? space_.tf_start : fixed_tf_;
  Problem problem;
  family_->Build(space_.start, tf, &problem, &tangents_, &final_time_tangents_);
  if (static_cast<int>(tangents_.size()) != nv)
    throw common::InputError("design space", "the family gives " +
                                                 std::to_string(tangents_.size()) +
                                                 " tangents for " + std::to_string(nv) +
                                                 " variables");
  objective_ = std::make_unique<OcpObjective>(problem, integrator_);
  for (const ProblemTangent& t : tangents_) CheckTangent(objective_->problem(), t);
  objective_->set_sensitivities(&tangents_, space_.free_final_time);
  current_p_ = space_.start;
  current_tf_ = tf;
  nc_ = objective_->num_parameters();
  control_lower_ = objective_->lower_bounds();
  control_upper_ = objective_->upper_bounds();
}

ParametricObjective::~ParametricObjective() = default;

int ParametricObjective::num_parameters() const { return nc_ + space_.size(); }

Eigen::VectorXd ParametricObjective::lower_bounds() const {
  Eigen::VectorXd out(num_parameters());
  out.head(nc_) = control_lower_;
  if (space_.free_final_time) out[nc_] = space_.tf_lower;
  out.tail(space_.num_variables()) = space_.lower;
  return out;
}

Eigen::VectorXd ParametricObjective::upper_bounds() const {
  Eigen::VectorXd out(num_parameters());
  out.head(nc_) = control_upper_;
  if (space_.free_final_time) out[nc_] = space_.tf_upper;
  out.tail(space_.num_variables()) = space_.upper;
  return out;
}

Eigen::VectorXd ParametricObjective::Start() const {
  Eigen::VectorXd z(num_parameters());
  z.head(nc_) = objective_->problem().InitialCoefficients();
  if (space_.free_final_time) z[nc_] = space_.tf_start;
  z.tail(space_.num_variables()) = space_.start;
  return z;
}

double ParametricObjective::FinalTime(const Eigen::VectorXd& z) const {
  return space_.free_final_time ? z[nc_] : fixed_tf_;
}

Eigen::VectorXd ParametricObjective::Variables(const Eigen::VectorXd& z) const {
  return z.tail(space_.num_variables());
}

Eigen::VectorXd ParametricObjective::ApplyInverseGram(const Eigen::VectorXd& b) const {
  Eigen::VectorXd out(b.size());
  out.head(nc_) = objective_->ApplyInverseGram(b.head(nc_));
  if (space_.free_final_time) out[nc_] = space_.tf_scale * space_.tf_scale * b[nc_];
  const int nv = space_.num_variables();
  out.tail(nv) = space_.scale.cwiseProduct(space_.scale).cwiseProduct(b.tail(nv));
  return out;
}

void ParametricObjective::SetDeadline(std::chrono::steady_clock::time_point deadline) {
  deadline_ = deadline;
  objective_->SetDeadline(deadline);
}

void ParametricObjective::AddCounters() {
  const EvaluationCounters& now = objective_->counters();
  counters_.forward_solves += now.forward_solves - counted_.forward_solves;
  counters_.backward_solves += now.backward_solves - counted_.backward_solves;
  counted_ = now;
}

bool ParametricObjective::MoveTo(const Eigen::VectorXd& p, double tf, std::string* error) {
  if (p == current_p_ && tf == current_tf_) return true;
  Problem problem;
  std::vector<ProblemTangent> tangents;
  std::vector<TerminalConstraintTangent> final_time;
  try {
    family_->Build(p, tf, &problem, &tangents, &final_time);
    auto next = std::make_unique<OcpObjective>(problem, integrator_);
    for (const ProblemTangent& t : tangents) CheckTangent(next->problem(), t);
    next->set_first_running_cost_scale(objective_->first_running_cost_scale());
    AddCounters();
    objective_ = std::move(next);
    counted_ = EvaluationCounters();
  } catch (const common::InputError& e) {
    if (error) *error = std::string("the problem at this design: ") + e.what();
    return false;
  }
  tangents_ = std::move(tangents);
  final_time_tangents_ = std::move(final_time);
  objective_->set_sensitivities(&tangents_, space_.free_final_time);
  objective_->SetDeadline(deadline_);
  current_p_ = p;
  current_tf_ = tf;
  return true;
}

bool ParametricObjective::Evaluate(const Eigen::VectorXd& z, double* cost,
                                   Eigen::VectorXd* gradient, std::string* error) {
  return Simulate(z, {}, nullptr, cost, gradient, nullptr, error);
}

bool ParametricObjective::Simulate(const Eigen::VectorXd& z, const std::vector<double>& times,
                                   dae::Trajectory* trajectory, double* cost,
                                   Eigen::VectorXd* gradient, AdjointTrajectory* adjoint,
                                   std::string* error) {
  if (z.size() != num_parameters())
    throw common::InputError("design vector", "expected " + std::to_string(num_parameters()) +
                                                  " values, got " + std::to_string(z.size()));
  if (!MoveTo(Variables(z), FinalTime(z), error)) return false;
  Eigen::VectorXd gc;
  const bool ok = objective_->Simulate(z.head(nc_), times, trajectory, cost,
                                       gradient ? &gc : nullptr, adjoint, error);
  AddCounters();
  if (!ok || !gradient) return ok;

  gradient->resize(num_parameters());
  gradient->head(nc_) = gc;
  Eigen::VectorXd design;
  if (!DesignGradient(objective_->last_adjoint_result(), objective_->running_cost(),
                      objective_->problem().final_time_weight, &design, error))
    return false;
  gradient->tail(space_.size()) = design;
  if (!gradient->allFinite()) {
    if (error) *error = "the gradient is not finite";
    return false;
  }
  return true;
}

bool ParametricObjective::DesignGradient(const AdjointResult& r, double running,
                                         double final_time_weight, Eigen::VectorXd* out,
                                         std::string* error) const {
  const Problem& problem = objective_->problem();
  out->resize(space_.size());
  int k = 0;
  if (space_.free_final_time) {
    const double horizon = problem.tf - problem.t0;
    (*out)[k++] = (running - r.time_scaling_integral) / horizon + final_time_weight;
  }
  const int nq = problem.model->nq();
  const Eigen::VectorXd& a0 = r.initial_adjoint;
  const Eigen::VectorXd m_a_v = problem.model->mass_diagonal().cwiseProduct(a0.segment(nq, nq));
  for (size_t j = 0; j < tangents_.size(); ++j) {
    Eigen::VectorXd dq, dv;
    if (!InitialStateTangent(static_cast<int>(j), &dq, &dv, error)) return false;
    (*out)[k++] = r.parameter_terms[j] - a0.segment(0, nq).dot(dq) - m_a_v.dot(dv);
  }
  return true;
}

bool ParametricObjective::InitialStateTangent(int j, Eigen::VectorXd* dq, Eigen::VectorXd* dv,
                                              std::string* error) const {
  const Problem& problem = objective_->problem();
  try {
    dae::ConsistentStateTangent(*problem.model, tangents_[j].model,
                                objective_->last_initial_state(), problem.InitialPositions(),
                                problem.InitialVelocities(), tangents_[j].q0, tangents_[j].v0,
                                problem.held_q, problem.held_v, dq, dv);
  } catch (const common::InputError& e) {
    if (error) *error = e.what();
    return false;
  }
  return true;
}

}  // namespace ocp
