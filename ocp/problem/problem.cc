#include "ocp/problem/problem.h"

#include <cmath>
#include <limits>

#include "common/input_error.h"

namespace ocp {

namespace {

void CheckSize(const Eigen::VectorXd& x, int n, const std::string& where, const std::string& what) {
  if (x.size() != 0 && x.size() != n)
    throw common::InputError(where, what + ": expected " + std::to_string(n) + " values, got " +
                                     std::to_string(x.size()));
  for (int i = 0; i < x.size(); ++i)
    if (std::isnan(x[i])) throw common::InputError(where, what + " contains NaN");
}

void CheckFinite(const Eigen::VectorXd& x, const std::string& where, const std::string& what) {
  for (int i = 0; i < x.size(); ++i)
    if (!std::isfinite(x[i])) throw common::InputError(where, what + " must be finite");
}

}  // namespace

void Problem::Validate() const {
  const std::string where = "problem '" + name + "'";
  if (!model) throw common::InputError(where, "has no model");
  if (!(final_time_weight >= 0.0) || !std::isfinite(final_time_weight))
    throw common::InputError(where, "the final-time weight must be finite and non-negative");
  const int nq = model->nq(), nlambda = model->nlambda(), nu = model->nu();
  if (nq <= 0) throw common::InputError(where, "the model has no bodies");
  if (nu <= 0) throw common::InputError(where, "the model has no control inputs");
  if (!std::isfinite(t0) || !std::isfinite(tf) || !(tf > t0))
    throw common::InputError(where, "need finite t0 < tf, got t0 = " + std::to_string(t0) +
                                     ", tf = " + std::to_string(tf));
  CheckSize(q0, nq, where, "initial coordinates q0");
  CheckSize(v0, nq, where, "initial velocities v0");
  CheckFinite(q0, where, "initial coordinates q0");
  CheckFinite(v0, where, "initial velocities v0");
  for (int i : held_q)
    if (i < 0 || i >= nq)
      throw common::InputError(where, "held coordinate index " + std::to_string(i) + " out of range");
  for (int i : held_v)
    if (i < 0 || i >= nq)
      throw common::InputError(where, "held velocity index " + std::to_string(i) + " out of range");
  if (!(max_initial_correction > 0.0))
    throw common::InputError(where, "max_initial_correction must be positive, got " + std::to_string(max_initial_correction));

  const std::string cw = "control";
  if (control.intervals < 1)
    throw common::InputError(cw, "need at least one interval, got " + std::to_string(control.intervals));
  CheckSize(control.initial_value, nu, cw, "initial value");
  CheckFinite(control.initial_value, cw, "initial value");
  CheckSize(control.lower, nu, cw, "lower bounds");
  CheckSize(control.upper, nu, cw, "upper bounds");
  const ControlParameterization p = MakeParameterization();
  CheckSize(control.initial_coefficients, p.num_parameters(), cw, "initial coefficients");
  CheckFinite(control.initial_coefficients, cw, "initial coefficients");
  const Eigen::VectorXd lo = p.ExpandBounds(control.lower, -INFINITY);
  const Eigen::VectorXd hi = p.ExpandBounds(control.upper, INFINITY);
  for (int j = 0; j < nu; ++j)
    if (lo[j] > hi[j])
      throw common::InputError(cw, "lower bound > upper bound for input '" + model->input(j).name +
                                    "'");
  const Eigen::VectorXd c = InitialCoefficients();
  for (int i = 0; i < c.size(); ++i)
    if (c[i] < lo[i] || c[i] > hi[i])
      throw common::InputError(cw, "initial guess of input '" + model->input(i % nu).name +
                                    "' lies outside its bounds");

  if (running_cost.empty() && terminal_cost.empty())
    throw common::InputError(where, "has no cost terms");
  for (const auto& t : running_cost) ValidateTerm(t, nq, nlambda, nu);
  for (const auto& t : terminal_cost) ValidateTerm(t, nq);
  ValidateConstraints(terminal_constraints, path_constraints, control.intervals,
                      integral_constraints);
}

Eigen::VectorXd Problem::InitialPositions() const {
  return q0.size() ? q0 : model->InitialPositions();
}

Eigen::VectorXd Problem::InitialVelocities() const {
  return v0.size() ? v0 : model->InitialVelocities();
}

ControlParameterization Problem::MakeParameterization() const {
  return ControlParameterization(control.kind, model->nu(), t0, tf, control.intervals);
}

Eigen::VectorXd Problem::InitialCoefficients() const {
  const ControlParameterization p = MakeParameterization();
  if (control.initial_coefficients.size()) return control.initial_coefficients;
  if (control.initial_value.size()) return p.Constant(control.initial_value);
  return Eigen::VectorXd::Zero(p.num_parameters());
}

CostFunctional Problem::MakeCost() const {
  return CostFunctional(running_cost, terminal_cost, model->nq(), model->nlambda(), model->nu());
}

}  // namespace ocp
