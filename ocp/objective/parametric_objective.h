// Co-design and free final time (docs/free-time-and-codesign.md): J over
//
//     z = [c (control coefficients), tf (when free), p (design variables)]
//
// for a family of problems that depend on p and tf. At each new (p, tf) the family builds the
// problem (its control grid uniform on [t0, tf]: a fixed grid in s = (t - t0) / (tf - t0), the
// time scaling of §3) and its tangents, and an OcpObjective evaluates it; the gradient comes
// from the same backward solve:
//
//     dJ/dc  = integral (g_u - a_v^T B) phi_k dt                              (design.md §4.4)
//     dJ/dp  = integral (g_p + a^T F_p) dt + h_p - boundary terms - (a_q^T dq0 + a_v^T M dv0)(t0)
//     dJ/dtf = (integral g dt - integral (a_q^T v + a_v^T M v') dt) / (tf - t0) + w_T
//
// (AdjointResult::parameter_terms, time_scaling_integral; dq0, dv0 by
// dae::ConsistentStateTangent). The bounds are the control's, [tf_lower, tf_upper] and the
// variables'; the metric (ApplyInverseGram) is the control's Gram matrix on c and diag(scale^2)
// on tf and p.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "dae/integrator_options.h"
#include "ocp/objective/objective.h"
#include "ocp/objective/ocp_objective.h"
#include "ocp/problem/problem.h"
#include "ocp/problem/problem_tangent.h"

namespace ocp {

// The problems as functions of the design variables p and the final time.
class ProblemFamily {
 public:
  virtual ~ProblemFamily() = default;
  // The problem at p with final time tf (the same control grid size for every tf), one
  // tangent per variable (d/dp_k of everything but tf) and, when final_time is non-null, the
  // explicit derivative of the terminal constraints with respect to tf (through the t their
  // functions use; one per constraint). Throws common::InputError when p makes the problem
  // invalid (a mass that becomes negative, an initial state that cannot be made consistent, ...).
  virtual void Build(const Eigen::VectorXd& p, double tf, Problem* problem,
                     std::vector<ProblemTangent>* tangents,
                     std::vector<TerminalConstraintTangent>* final_time) const = 0;
};

// What of z is free besides c, with bounds and scales.
struct DesignSpace {
  bool free_final_time = false;
  double tf_start = 1.0, tf_lower = 0.0, tf_upper = 0.0, tf_scale = 1.0;  // when free
  std::vector<std::string> names;             // the design variables
  Eigen::VectorXd start, lower, upper, scale;  // one per variable (scale > 0)
  int num_variables() const { return static_cast<int>(start.size()); }
  int size() const { return (free_final_time ? 1 : 0) + num_variables(); }
};

class ParametricObjective : public Objective {
 public:
  // family must outlive the objective. Builds the problem at the start (throws
  // common::InputError as the family does).
  ParametricObjective(const ProblemFamily* family, const DesignSpace& space, double fixed_tf,
                      const dae::IntegratorOptions& integrator);
  ~ParametricObjective() override;

  int num_parameters() const override;
  int num_control_coefficients() const { return nc_; }
  Eigen::VectorXd lower_bounds() const override;
  Eigen::VectorXd upper_bounds() const override;
  bool Evaluate(const Eigen::VectorXd& z, double* cost, Eigen::VectorXd* gradient,
                std::string* error) override;
  Eigen::VectorXd ApplyInverseGram(const Eigen::VectorXd& b) const override;
  void SetDeadline(std::chrono::steady_clock::time_point deadline) override;
  const EvaluationCounters& counters() const override { return counters_; }

  // z at the start: the problem's initial control, tf_start, the variables' start.
  Eigen::VectorXd Start() const;
  // The final time and the variables of z.
  double FinalTime(const Eigen::VectorXd& z) const;
  Eigen::VectorXd Variables(const Eigen::VectorXd& z) const;
  // Evaluate with outputs (as OcpObjective::Simulate), on the problem at z's (p, tf).
  bool Simulate(const Eigen::VectorXd& z, const std::vector<double>& times,
                dae::Trajectory* trajectory, double* cost, Eigen::VectorXd* gradient,
                AdjointTrajectory* adjoint, std::string* error);
  // The objective of the problem at the last evaluated (p, tf), and that problem.
  OcpObjective& current() { return *objective_; }
  const Problem& problem() const { return objective_->problem(); }
  const DesignSpace& space() const { return space_; }
  // Of that problem: the variables' tangents and the terminal constraints' explicit dependence
  // on tf (ProblemFamily::Build).
  const std::vector<ProblemTangent>& tangents() const { return tangents_; }
  const std::vector<TerminalConstraintTangent>& final_time_tangents() const {
    return final_time_tangents_;
  }
  // The (tf, p) part of a functional's gradient (space().size() entries) from its backward
  // solve r on the current problem, with the sensitivities this objective sets: for J,
  // running = its running cost and final_time_weight = the problem's; for a terminal
  // functional, 0 and 0 (its explicit dependence on tf and p is the caller's). The formulas of
  // the header's comment. False with *error when the initial state's tangent fails.
  bool DesignGradient(const AdjointResult& r, double running, double final_time_weight,
                      Eigen::VectorXd* out, std::string* error) const;
  // The derivative (dq0, dv0) of the consistent initial state of the last evaluation along
  // variable j's tangent (dae::ConsistentStateTangent). False with *error when it fails.
  bool InitialStateTangent(int j, Eigen::VectorXd* dq, Eigen::VectorXd* dv,
                           std::string* error) const;
  // Adds the solves of current() since the last call to counters() (Evaluate does it; a caller
  // that runs current()'s methods itself calls it after them).
  void AddCounters();

 private:
  // Rebuilds the problem and its objective when (p, tf) changed; false with *error when the
  // family refuses p (an invalid problem there).
  bool MoveTo(const Eigen::VectorXd& p, double tf, std::string* error);

  const ProblemFamily* family_;
  DesignSpace space_;
  double fixed_tf_;
  dae::IntegratorOptions integrator_;
  int nc_ = 0;
  Eigen::VectorXd control_lower_, control_upper_;
  Eigen::VectorXd current_p_;
  double current_tf_ = 0.0;
  std::vector<ProblemTangent> tangents_;
  std::vector<TerminalConstraintTangent> final_time_tangents_;
  std::unique_ptr<OcpObjective> objective_;
  EvaluationCounters counters_, counted_;  // totals; of objective_ already added
  std::chrono::steady_clock::time_point deadline_ = std::chrono::steady_clock::time_point::max();
};

}  // namespace ocp
