#include "ocp/objective/constrained_parametric_problem.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/input_error.h"

namespace ocp {

ConstrainedParametricProblem::ConstrainedParametricProblem(
    const ProblemFamily* family, const DesignSpace& space, double fixed_tf,
    const dae::IntegratorOptions& integrator, const Eigen::VectorXd& initial_coefficients)
    : objective_(family, space, fixed_tf, integrator), path_(objective_.problem()),
      start_(objective_.Start()) {
  const int nc = objective_.num_control_coefficients();
  if (initial_coefficients.size()) {
    if (initial_coefficients.size() != nc)
      throw common::InputError("initial coefficients",
                               "expected " + std::to_string(nc) + " values, got " +
                                   std::to_string(initial_coefficients.size()));
    start_.head(nc) = initial_coefficients;
  }
  const Problem& problem = objective_.problem();
  if (!problem.path_constraints.empty() && !integrator.restart_at_continuous_breakpoints)
    throw common::InputError("constraint '" + problem.path_constraints[0].name + "'",
                             "a path constraint needs a restart of the forward solve at every "
                             "control node (restart_at_continuous_breakpoints)");
  for (const PathConstraint& c : problem.path_constraints)
    if (c.aggregated())
      throw common::InputError("constraint '" + c.name + "'",
                               "KS aggregates are not implemented together with a free final "
                               "time or design variables");
  num_terminal_ = static_cast<int>(problem.terminal_constraints.size());
  num_path_constraints_ = static_cast<int>(problem.path_constraints.size());
  const int nf = first_integral_functional() + path_.num_integrals();
  for (int f = 0; f < nf; ++f) {
    double lower = 0.0, upper = 0.0;
    Bounds(f, &lower, &upper);
    std::string name;
    int group = -1, grid_index = -1;
    if (f < num_terminal_) {
      name = problem.terminal_constraints[f].name;
    } else if (f < first_integral_functional()) {
      const ParametricPathFunctionals::Point& pt = path_.points()[f - num_terminal_];
      name = problem.path_constraints[pt.constraint].name + "[" + std::to_string(pt.grid_index) +
             "]";
      group = pt.constraint;
      grid_index = pt.grid_index;
    } else {
      name = problem.integral_constraints[f - first_integral_functional()].name;
    }
    AddRows(name, f, lower, upper, group, grid_index);
  }
  for (const TerminalConstraint& c : problem.terminal_constraints) equality_.push_back(c.equality());
  for (const PathConstraint& c : problem.path_constraints) equality_.push_back(c.equality());
  for (const IntegralConstraint& c : problem.integral_constraints) equality_.push_back(c.equality());
}

void ConstrainedParametricProblem::AddRows(const std::string& name, int f, double lower,
                                           double upper, int group, int grid_index) {
  if (lower == upper) {
    info_.push_back({name, true, group, grid_index});
    rows_.push_back({f, 1.0});
    return;
  }
  if (std::isfinite(upper)) {
    info_.push_back({name + " <= upper", false, group, grid_index});
    rows_.push_back({f, 1.0});
  }
  if (std::isfinite(lower)) {
    // A range's lower rows form their own group (relative maxima of lower - g).
    info_.push_back({name + " >= lower", false, group < 0 ? -1 : group + num_path_constraints_,
                     grid_index});
    rows_.push_back({f, -1.0});
  }
}

void ConstrainedParametricProblem::Bounds(int f, double* lower, double* upper) const {
  const Problem& problem = objective_.problem();
  if (f < num_terminal_) {
    *lower = problem.terminal_constraints[f].lower;
    *upper = problem.terminal_constraints[f].upper;
  } else if (f < first_integral_functional()) {
    const PathConstraint& c = problem.path_constraints[path_.points()[f - num_terminal_].constraint];
    *lower = c.lower;
    *upper = c.upper;
  } else {
    const IntegralConstraint& c = problem.integral_constraints[f - first_integral_functional()];
    *lower = c.lower;
    *upper = c.upper;
  }
}

void ConstrainedParametricProblem::BoundTangents(int f, const ProblemTangent& t, double* lower,
                                                 double* upper) const {
  *lower = *upper = 0.0;
  if (f < num_terminal_) {
    if (t.terminal_constraints.empty()) return;
    *lower = t.terminal_constraints[f].lower;
    *upper = t.terminal_constraints[f].upper;
  } else if (f < first_integral_functional()) {
    if (t.path_constraints.empty()) return;
    const PointConstraintTangent& c =
        t.path_constraints[path_.points()[f - num_terminal_].constraint];
    *lower = c.lower;
    *upper = c.upper;
  } else {
    if (t.integral_constraints.empty()) return;
    const PointConstraintTangent& c = t.integral_constraints[f - first_integral_functional()];
    *lower = c.lower;
    *upper = c.upper;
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
  double lower = 0.0, upper = 0.0;
  Bounds(row.functional, &lower, &upper);
  return row.sign > 0.0 ? upper : lower;
}

bool ConstrainedParametricProblem::Evaluate(const Eigen::VectorXd& z, double* cost,
                                            Eigen::VectorXd* values, std::string* why) {
  std::string error;
  dae::Trajectory states;
  const double t0 = objective_.problem().t0, tf = objective_.FinalTime(z);
  const bool ok = path_.empty()
                      ? objective_.Evaluate(z, cost, nullptr, &error)
                      : objective_.Simulate(z, path_.Times(t0, tf), &states, cost, nullptr,
                                            nullptr, &error);
  if (!ok) {
    if (why) *why = error;
    return false;
  }
  const Problem& problem = objective_.problem();
  // The rows were made from the bounds at the start: a design that turns a range into an
  // equality (or back) would change them.
  std::vector<bool> equality;
  for (const TerminalConstraint& c : problem.terminal_constraints) equality.push_back(c.equality());
  for (const PathConstraint& c : problem.path_constraints) equality.push_back(c.equality());
  for (const IntegralConstraint& c : problem.integral_constraints) equality.push_back(c.equality());
  bool same = equality == equality_;
  for (const Row& row : rows_) same = same && std::isfinite(Bound(row));
  if (!same) {
    if (why) *why = "the constraints' kinds (equality, bounds) change with the design variables";
    return false;
  }
  dae::ForwardIntegrator& f = objective_.current().integrator();
  if (!path_.points().empty() &&
      f.num_segments() != objective_.current().parameterization().intervals()) {
    if (why) *why = "path constraints need a forward restart at every control node";
    return false;
  }
  const dae::ConsistentState& xf = f.segment_end_state(f.num_segments() - 1);
  Eigen::VectorXd g(first_integral_functional() + path_.num_integrals());
  try {
    for (int k = 0; k < num_terminal_; ++k)
      g[k] = problem.terminal_constraints[k].g(xf.q, xf.v, nullptr, nullptr);
    if (!path_.empty())
      g.tail(g.size() - num_terminal_) =
          path_.Values(&objective_.current(), z.head(objective_.num_control_coefficients()),
                       states);
  } catch (const std::exception& e) {
    if (why) *why = std::string("constraint functionals: ") + e.what();
    return false;
  }
  if (!g.allFinite()) {
    if (why) *why = "a constraint functional is not finite";
    return false;
  }
  g_ = g;
  states_ = std::move(states);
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

// dJ/dz and, as the rows of *functionals, dg_f/dz of the needed functionals f: the terminal
// ones here, the path points and integrals by path_ on the same recording.
bool ConstrainedParametricProblem::FunctionalGradients(const std::vector<int>& needed,
                                                       Eigen::VectorXd* cost_gradient,
                                                       Eigen::MatrixXd* functionals) {
  OcpObjective& o = objective_.current();
  const Problem& problem = o.problem();
  const std::vector<TerminalConstraint>& all = problem.terminal_constraints;
  const int nq = problem.model->nq(), nc = objective_.num_control_coefficients();
  std::vector<int> terminal, points, integrals;
  for (int f : needed) {
    if (f < num_terminal_) terminal.push_back(f);
    else if (f < first_integral_functional()) points.push_back(f - num_terminal_);
    else integrals.push_back(f - first_integral_functional());
  }
  auto gradients = [&](const dae::ConsistentState& xf) {
    Eigen::MatrixXd w(terminal.size(), 2 * nq);
    for (size_t k = 0; k < terminal.size(); ++k) {
      Eigen::VectorXd g_q, g_v;
      all[terminal[k]].g(xf.q, xf.v, &g_q, &g_v);
      w.row(k) << g_q.transpose(), g_v.transpose();
    }
    return w;
  };
  Eigen::VectorXd gc;
  Eigen::MatrixXd s, s_points, s_integrals;
  bool solved = o.TerminalFunctionalGradients(z_.head(nc), gradients, &gc, &s, &gradient_error_);
  if (solved)
    solved = path_.Gradients(&objective_, z_.head(nc), states_, points, integrals, &s_points,
                             &s_integrals, &gradient_error_);
  objective_.AddCounters();
  if (!solved) return false;
  const int nd = objective_.space().size();
  cost_gradient->resize(num_variables());
  functionals->resize(needed.size(), num_variables());
  cost_gradient->head(nc) = gc;
  Eigen::VectorXd design;
  if (!objective_.DesignGradient(o.last_adjoint_result(), o.running_cost(),
                                 problem.final_time_weight, &design, &gradient_error_))
    return false;
  cost_gradient->tail(nd) = design;
  dae::ForwardIntegrator& f = o.integrator();
  const dae::ConsistentState& xf = f.segment_end_state(f.num_segments() - 1);
  size_t next_terminal = 0, next_point = 0, next_integral = 0;
  for (size_t k = 0; k < needed.size(); ++k) {
    const Eigen::Index row = static_cast<Eigen::Index>(k);
    if (needed[k] >= first_integral_functional()) {
      functionals->row(row) = s_integrals.row(static_cast<Eigen::Index>(next_integral++));
      continue;
    }
    if (needed[k] >= num_terminal_) {
      functionals->row(row) = s_points.row(static_cast<Eigen::Index>(next_point++));
      continue;
    }
    const size_t t = next_terminal++;
    if (!objective_.DesignGradient(o.last_functional_adjoints()[t], 0.0, 0.0, &design,
                                   &gradient_error_))
      return false;
    functionals->row(row).head(nc) = s.row(static_cast<Eigen::Index>(t));
    functionals->row(row).tail(nd) =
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
      double lower = 0.0, upper = 0.0;
      BoundTangents(row.functional, d, &lower, &upper);
      dbound[j++] = row.sign > 0.0 ? upper : lower;
    }
    jacobian->row(i) = row.sign * s.row(k);
    jacobian->row(i).tail(nd) -= row.sign * dbound;
  }
}

}  // namespace ocp
