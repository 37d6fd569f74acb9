#include "ocp/objective/constrained_control_problem.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/input_error.h"

namespace ocp {

ConstrainedControlProblem::ConstrainedControlProblem(const Problem& problem,
                                                     const dae::IntegratorOptions& integrator,
                                                     const Eigen::VectorXd& start,
                                                     const AdjointOptions& adjoint)
    : functionals_(problem.terminal_constraints), objective_(problem, integrator, adjoint),
      start_(start) {
  if (start_.size() != objective_.num_parameters())
    throw common::InputError("constrained problem", "the start has " +
                                                        std::to_string(start_.size()) +
                                                        " variables, the objective " +
                                                        std::to_string(num_variables()));
  for (size_t k = 0; k < functionals_.size(); ++k) {
    const TerminalConstraint& c = functionals_[k];
    const int f = static_cast<int>(k);
    if (c.equality()) {
      info_.push_back({c.name, true, -1, -1});
      rows_.push_back({f, 1.0, c.upper});
      continue;
    }
    if (std::isfinite(c.upper)) {
      info_.push_back({c.name + " <= upper", false, -1, -1});
      rows_.push_back({f, 1.0, c.upper});
    }
    if (std::isfinite(c.lower)) {
      info_.push_back({c.name + " >= lower", false, -1, -1});
      rows_.push_back({f, -1.0, c.lower});
    }
  }
}

std::vector<std::string> ConstrainedControlProblem::variable_names() const {
  std::vector<std::string> names;
  for (int k = 0; k < num_variables(); ++k) names.push_back("c" + std::to_string(k));
  return names;
}

Eigen::VectorXd ConstrainedControlProblem::FunctionalValues(const dae::ConsistentState& xf) const {
  Eigen::VectorXd g(functionals_.size());
  for (size_t k = 0; k < functionals_.size(); ++k)
    g[k] = functionals_[k].g(xf.q, xf.v, nullptr, nullptr);
  return g;
}

bool ConstrainedControlProblem::Evaluate(const Eigen::VectorXd& z, double* cost,
                                         Eigen::VectorXd* values, std::string* why) {
  std::string error;
  if (!objective_.Evaluate(z, cost, nullptr, &error)) {
    if (why) *why = error;
    return false;
  }
  dae::ForwardIntegrator& f = objective_.integrator();
  g_ = FunctionalValues(f.segment_end_state(f.num_segments() - 1));
  if (!g_.allFinite()) {
    if (why) *why = "a constraint functional is not finite";
    return false;
  }
  values->resize(rows_.size());
  for (size_t r = 0; r < rows_.size(); ++r)
    (*values)[r] = rows_[r].sign * (g_[rows_[r].functional] - rows_[r].bound);
  z_ = z;
  return true;
}

// A failed solve (which Evaluate at the same z survived) leaves NaN gradients: the minimisers
// see an invalid number and stop there; gradient_error() says why.
void ConstrainedControlProblem::Gradients(const std::vector<int>& which,
                                          Eigen::VectorXd* cost_gradient,
                                          Eigen::MatrixXd* jacobian) {
  std::vector<int> needed;  // distinct functionals of the rows asked for
  for (int r : which)
    if (std::find(needed.begin(), needed.end(), rows_[r].functional) == needed.end())
      needed.push_back(rows_[r].functional);
  const int nq = objective_.problem().model->nq();
  auto gradients = [&](const dae::ConsistentState& xf) {
    Eigen::MatrixXd w(needed.size(), 2 * nq);
    for (size_t k = 0; k < needed.size(); ++k) {
      Eigen::VectorXd g_q, g_v;
      functionals_[needed[k]].g(xf.q, xf.v, &g_q, &g_v);
      w.row(k) << g_q.transpose(), g_v.transpose();
    }
    return w;
  };
  Eigen::MatrixXd s;
  gradient_error_.clear();
  jacobian->resize(which.size(), num_variables());
  if (!objective_.TerminalFunctionalGradients(z_, gradients, cost_gradient, &s,
                                              &gradient_error_)) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    cost_gradient->setConstant(num_variables(), nan);
    jacobian->setConstant(nan);
    return;
  }
  for (size_t i = 0; i < which.size(); ++i) {
    const Row& row = rows_[which[i]];
    const int k = static_cast<int>(std::find(needed.begin(), needed.end(), row.functional) -
                                   needed.begin());
    jacobian->row(i) = row.sign * s.row(k);
  }
}

}  // namespace ocp
