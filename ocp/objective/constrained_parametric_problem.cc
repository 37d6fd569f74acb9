#include "ocp/objective/constrained_parametric_problem.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/input_error.h"

namespace ocp {

ConstrainedParametricProblem::ConstrainedParametricProblem(
    const ProblemFamily* family, const DesignSpace& space, double fixed_tf,
    const dae::IntegratorOptions& integrator, const Eigen::VectorXd& initial_coefficients)
    : objective_(family, space, fixed_tf, integrator), start_(objective_.Start()) {
  const int nc = objective_.num_control_coefficients();
  if (initial_coefficients.size()) {
    if (initial_coefficients.size() != nc)
      throw common::InputError("initial coefficients",
                               "expected " + std::to_string(nc) + " values, got " +
                                   std::to_string(initial_coefficients.size()));
    start_.head(nc) = initial_coefficients;
  }
  const std::vector<TerminalConstraint>& functionals = objective_.problem().terminal_constraints;
  for (size_t k = 0; k < functionals.size(); ++k) {
    const TerminalConstraint& c = functionals[k];
    const int f = static_cast<int>(k);
    equality_.push_back(c.equality());
    if (c.equality()) {
      info_.push_back({c.name, true, -1, -1});
      rows_.push_back({f, 1.0});
      continue;
    }
    if (std::isfinite(c.upper)) {
      info_.push_back({c.name + " <= upper", false, -1, -1});
      rows_.push_back({f, 1.0});
    }
    if (std::isfinite(c.lower)) {
      info_.push_back({c.name + " >= lower", false, -1, -1});
      rows_.push_back({f, -1.0});
    }
  }
}

std::vector<std::string> ConstrainedParametricProblem::variable_names() const {
  std::vector<std::string> names;
  const int nc = objective_.num_control_coefficients();
  for (int k = 0; k < nc; ++k) names.push_back("c" + std::to_string(k));
  if (objective_.space().free_final_time) names.push_back("tf");
  for (const std::string& n : objective_.space().names) names.push_back(n);
  return names;
}

double ConstrainedParametricProblem::Bound(const Row& row) const {
  const TerminalConstraint& c = objective_.problem().terminal_constraints[row.functional];
  return row.sign > 0.0 ? c.upper : c.lower;
}

bool ConstrainedParametricProblem::Evaluate(const Eigen::VectorXd& z, double* cost,
                                            Eigen::VectorXd* values, std::string* why) {
  std::string error;
  if (!objective_.Evaluate(z, cost, nullptr, &error)) {
    if (why) *why = error;
    return false;
  }
  const std::vector<TerminalConstraint>& functionals = objective_.problem().terminal_constraints;
  // The rows were made from the bounds at the start: a design that turns a range into an
  // equality (or back) would change them.
  bool same = functionals.size() == equality_.size();
  for (size_t k = 0; same && k < functionals.size(); ++k)
    same = functionals[k].equality() == equality_[k];
  for (const Row& row : rows_) same = same && std::isfinite(Bound(row));
  if (!same) {
    if (why) *why = "the constraints' kinds (equality, bounds) change with the design variables";
    return false;
  }
  dae::ForwardIntegrator& f = objective_.current().integrator();
  const dae::ConsistentState& xf = f.segment_end_state(f.num_segments() - 1);
  g_.resize(functionals.size());
  for (size_t k = 0; k < functionals.size(); ++k)
    g_[k] = functionals[k].g(xf.q, xf.v, nullptr, nullptr);
  if (!g_.allFinite()) {
    if (why) *why = "a constraint functional is not finite";
    return false;
  }
  values->resize(rows_.size());
  for (size_t r = 0; r < rows_.size(); ++r)
    (*values)[r] = rows_[r].sign * (g_[rows_[r].functional] - Bound(rows_[r]));
  z_ = z;
  return true;
}

Eigen::VectorXd ConstrainedParametricProblem::ExplicitDesignGradient(
    int f, const Eigen::VectorXd& q, const Eigen::VectorXd& v) const {
  Eigen::VectorXd out = Eigen::VectorXd::Zero(objective_.space().size());
  int k = 0;
  if (objective_.space().free_final_time) {
    const std::vector<TerminalConstraintTangent>& t = objective_.final_time_tangents();
    if (!t.empty() && t[f].g) out[k] = t[f].g(q, v);
    ++k;
  }
  for (const ProblemTangent& d : objective_.tangents()) {
    if (!d.terminal_constraints.empty() && d.terminal_constraints[f].g)
      out[k] = d.terminal_constraints[f].g(q, v);
    ++k;
  }
  return out;
}

// dJ/dz and, as the rows of *functionals, dg_f/dz of the needed functionals f.
bool ConstrainedParametricProblem::FunctionalGradients(const std::vector<int>& needed,
                                                       Eigen::VectorXd* cost_gradient,
                                                       Eigen::MatrixXd* functionals) {
  OcpObjective& o = objective_.current();
  const Problem& problem = o.problem();
  const std::vector<TerminalConstraint>& all = problem.terminal_constraints;
  const int nq = problem.model->nq(), nc = objective_.num_control_coefficients();
  auto gradients = [&](const dae::ConsistentState& xf) {
    Eigen::MatrixXd w(needed.size(), 2 * nq);
    for (size_t k = 0; k < needed.size(); ++k) {
      Eigen::VectorXd g_q, g_v;
      all[needed[k]].g(xf.q, xf.v, &g_q, &g_v);
      w.row(k) << g_q.transpose(), g_v.transpose();
    }
    return w;
  };
  Eigen::VectorXd gc;
  Eigen::MatrixXd s;
  const bool solved =
      o.TerminalFunctionalGradients(z_.head(nc), gradients, &gc, &s, &gradient_error_);
  objective_.AddCounters();
  if (!solved) return false;
  const int nd = objective_.space().size();
  cost_gradient->resize(num_variables());
  functionals->resize(needed.size(), num_variables());
  cost_gradient->head(nc) = gc;
  functionals->leftCols(nc) = s;
  Eigen::VectorXd design;
  if (!objective_.DesignGradient(o.last_adjoint_result(), o.running_cost(),
                                 problem.final_time_weight, &design, &gradient_error_))
    return false;
  cost_gradient->tail(nd) = design;
  dae::ForwardIntegrator& f = o.integrator();
  const dae::ConsistentState& xf = f.segment_end_state(f.num_segments() - 1);
  for (size_t k = 0; k < needed.size(); ++k) {
    if (!objective_.DesignGradient(o.last_functional_adjoints()[k], 0.0, 0.0, &design,
                                   &gradient_error_))
      return false;
    functionals->row(k).tail(nd) =
        (design + ExplicitDesignGradient(needed[k], xf.q, xf.v)).transpose();
  }
  if (!cost_gradient->allFinite() || !functionals->allFinite()) {
    gradient_error_ = "a gradient is not finite";
    return false;
  }
  return true;
}

void ConstrainedParametricProblem::Gradients(const std::vector<int>& which,
                                             Eigen::VectorXd* cost_gradient,
                                             Eigen::MatrixXd* jacobian) {
  std::vector<int> needed;  // distinct functionals of the rows asked for
  for (int r : which)
    if (std::find(needed.begin(), needed.end(), rows_[r].functional) == needed.end())
      needed.push_back(rows_[r].functional);
  gradient_error_.clear();
  Eigen::MatrixXd s;
  jacobian->resize(which.size(), num_variables());
  if (!FunctionalGradients(needed, cost_gradient, &s)) {
    if (gradient_error_.empty()) gradient_error_ = "the constraint gradients failed";
    const double nan = std::numeric_limits<double>::quiet_NaN();
    cost_gradient->setConstant(num_variables(), nan);
    jacobian->setConstant(nan);
    return;
  }
  const int nd = objective_.space().size();
  for (size_t i = 0; i < which.size(); ++i) {
    const Row& row = rows_[which[i]];
    const int k = static_cast<int>(std::find(needed.begin(), needed.end(), row.functional) -
                                   needed.begin());
    Eigen::RowVectorXd dbound = Eigen::RowVectorXd::Zero(nd);
    int j = objective_.space().free_final_time ? 1 : 0;  // the bounds do not depend on tf
    for (const ProblemTangent& d : objective_.tangents()) {
      if (!d.terminal_constraints.empty()) {
        const TerminalConstraintTangent& t = d.terminal_constraints[row.functional];
        dbound[j] = row.sign > 0.0 ? t.upper : t.lower;
      }
      ++j;
    }
    jacobian->row(i) = row.sign * s.row(k);
    jacobian->row(i).tail(nd) -= row.sign * dbound;
  }
}

}  // namespace ocp
