#include "ocp/problem/problem_tangent.h"

#include "common/input_error.h"

namespace ocp {

namespace {

template <class Term>
double TermTangent(const Term& term, const CostTermTangent& d, const Eigen::VectorXd& x) {
  double out = 0.0;
  for (size_t i = 0; i < term.indices.size(); ++i) {
    const double target = term.targets.size() ? term.targets[i] : 0.0;
    const double e = x[term.indices[i]] - target;
    if (d.weights.size()) out += 0.5 * d.weights[i] * e * e;
    if (d.targets.size()) out -= term.weights[i] * e * d.targets[i];
  }
  return out;
}

template <class Term>
void CheckTerms(const std::vector<Term>& terms, const std::vector<CostTermTangent>& d,
                const char* what) {
  if (d.empty()) return;
  bool ok = d.size() == terms.size();
  for (size_t k = 0; ok && k < d.size(); ++k) {
    const Eigen::Index n = static_cast<Eigen::Index>(terms[k].indices.size());
    ok = (d[k].weights.size() == 0 || d[k].weights.size() == n) &&
         (d[k].targets.size() == 0 || d[k].targets.size() == n);
  }
  if (!ok) throw common::InputError("problem tangent", std::string("the ") + what +
                                                           " cost terms' sizes do not match");
}

}  // namespace

ProblemTangent ZeroProblemTangent(const Problem& problem) {
  ProblemTangent t;
  t.model = dae::ZeroTangent(*problem.model);
  t.q0 = Eigen::VectorXd::Zero(problem.model->nq());
  t.v0 = Eigen::VectorXd::Zero(problem.model->nq());
  t.running.resize(problem.running_cost.size());
  t.terminal.resize(problem.terminal_cost.size());
  return t;
}

void CheckTangent(const Problem& problem, const ProblemTangent& tangent) {
  const int nq = problem.model->nq();
  if (tangent.q0.size() != nq || tangent.v0.size() != nq)
    throw common::InputError("problem tangent", "the initial state's size does not match");
  CheckTerms(problem.running_cost, tangent.running, "running");
  CheckTerms(problem.terminal_cost, tangent.terminal, "terminal");
  if (!tangent.terminal_constraints.empty() &&
      tangent.terminal_constraints.size() != problem.terminal_constraints.size())
    throw common::InputError("problem tangent", "the terminal constraints' sizes do not match");
  if (!tangent.path_constraints.empty() &&
      tangent.path_constraints.size() != problem.path_constraints.size())
    throw common::InputError("problem tangent", "the path constraints' sizes do not match");
  if (!tangent.integral_constraints.empty() &&
      tangent.integral_constraints.size() != problem.integral_constraints.size())
    throw common::InputError("problem tangent", "the integral constraints' sizes do not match");
}

ProblemTangent WithoutCostTangent(const ProblemTangent& tangent) {
  ProblemTangent out;
  out.model = tangent.model;
  out.q0 = tangent.q0;
  out.v0 = tangent.v0;
  return out;
}

double RunningCostTangent(const Problem& problem, const ProblemTangent& tangent,
                          const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                          const Eigen::VectorXd& lambda, const Eigen::VectorXd& u) {
  double out = 0.0;
  for (size_t k = 0; k < tangent.running.size(); ++k) {
    const RunningTerm& term = problem.running_cost[k];
    const Eigen::VectorXd* x = &u;
    if (term.variable == Variable::kCoordinate) x = &q;
    if (term.variable == Variable::kVelocity) x = &v;
    if (term.variable == Variable::kMultiplier) x = &lambda;
    out += TermTangent(term, tangent.running[k], *x);
  }
  return out;
}

double TerminalCostTangent(const Problem& problem, const ProblemTangent& tangent,
                           const Eigen::VectorXd& q, const Eigen::VectorXd& v) {
  double out = 0.0;
  for (size_t k = 0; k < tangent.terminal.size(); ++k) {
    const TerminalTerm& term = problem.terminal_cost[k];
    out += TermTangent(term, tangent.terminal[k], term.variable == Variable::kVelocity ? v : q);
  }
  return out;
}

bool HasRunningCostTangent(const ProblemTangent& tangent) {
  for (const CostTermTangent& d : tangent.running)
    if ((d.weights.size() && !d.weights.isZero(0.0)) || (d.targets.size() && !d.targets.isZero(0.0)))
      return true;
  return false;
}

}  // namespace ocp
