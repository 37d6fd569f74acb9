#include "ocp/problem/cost_terms.h"

#include <cmath>

#include "common/input_error.h"

namespace ocp {

const char* VariableName(Variable v) {
  switch (v) {
    case Variable::kCoordinate: return "coordinate";
    case Variable::kVelocity: return "velocity";
    case Variable::kMultiplier: return "multiplier";
    case Variable::kControl: return "control";
  }
  return "?";
}

namespace {

std::vector<int> LookUp(const std::vector<std::string>& all, const std::vector<std::string>& wanted,
                        const std::string& what, const std::string& term) {
  std::vector<int> idx;
  if (wanted.empty()) {
    for (size_t i = 0; i < all.size(); ++i) idx.push_back(static_cast<int>(i));
    return idx;
  }
  for (const auto& name : wanted) {
    int found = -1;
    for (size_t i = 0; i < all.size(); ++i)
      if (all[i] == name) found = static_cast<int>(i);
    if (found < 0) {
      std::string known;
      for (const auto& a : all) known += (known.empty() ? "" : ", ") + a;
      throw common::InputError("cost term '" + term + "'",
                            "unknown " + what + " '" + name + "' (known: " + known + ")");
    }
    idx.push_back(found);
  }
  return idx;
}

Eigen::VectorXd Broadcast(const Eigen::VectorXd& w, size_t n, const std::string& term,
                          const char* what) {
  if (w.size() == 1 && n != 1) return Eigen::VectorXd::Constant(n, w[0]);
  if (w.size() != 0 && static_cast<size_t>(w.size()) != n)
    throw common::InputError("cost term '" + term + "'",
                          std::string(what) + ": expected " + std::to_string(n) + " values, got " +
                              std::to_string(w.size()));
  return w;
}

template <class Term>
Term MakeTerm(std::string name, Variable var, std::vector<int> idx, const Eigen::VectorXd& w,
              const Eigen::VectorXd& t) {
  Term term;
  term.name = std::move(name);
  term.variable = var;
  term.weights = Broadcast(w, idx.size(), term.name, "weights");
  term.targets = Broadcast(t, idx.size(), term.name, "targets");
  term.indices = std::move(idx);
  return term;
}

void CheckCommon(const std::string& name, Variable var, const std::vector<int>& indices,
                 const Eigen::VectorXd& weights, const Eigen::VectorXd& targets, int size) {
  const std::string where = "cost term '" + name + "'";
  if (indices.empty()) throw common::InputError(where, "selects no components");
  if (static_cast<size_t>(weights.size()) != indices.size())
    throw common::InputError(where, "needs one weight per component (" +
                                     std::to_string(indices.size()) + "), got " +
                                     std::to_string(weights.size()));
  if (targets.size() != 0 && static_cast<size_t>(targets.size()) != indices.size())
    throw common::InputError(where, "needs one target per component (" +
                                     std::to_string(indices.size()) + "), got " +
                                     std::to_string(targets.size()));
  for (int i : indices)
    if (i < 0 || i >= size)
      throw common::InputError(where, std::string(VariableName(var)) + " index " + std::to_string(i) +
                                       " out of range [0, " + std::to_string(size) + ")");
  for (int i = 0; i < weights.size(); ++i)
    if (!std::isfinite(weights[i]) || weights[i] < 0.0)
      throw common::InputError(where, "weight " + std::to_string(weights[i]) +
                                       " must be finite and >= 0");
  for (int i = 0; i < targets.size(); ++i)
    if (!std::isfinite(targets[i])) throw common::InputError(where, "target must be finite");
}

int SizeOf(Variable var, int nq, int nlambda, int nu) {
  switch (var) {
    case Variable::kCoordinate:
    case Variable::kVelocity: return nq;
    case Variable::kMultiplier: return nlambda;
    case Variable::kControl: return nu;
  }
  return 0;
}

double Target(const Eigen::VectorXd& targets, int i) { return targets.size() ? targets[i] : 0.0; }

}  // namespace

RunningTerm ControlSquares(const dae::DescriptorModel& model, const Eigen::VectorXd& weights) {
  std::vector<int> idx;
  for (int j = 0; j < model.nu(); ++j) idx.push_back(j);
  return MakeTerm<RunningTerm>("control effort", Variable::kControl, idx, weights,
                               Eigen::VectorXd());
}

RunningTerm ControlSquares(const dae::DescriptorModel& model, double weight) {
  return ControlSquares(model, Eigen::VectorXd::Constant(model.nu(), weight));
}

RunningTerm ReactionSquares(const dae::DescriptorModel& model, const std::string& joint,
                            double weight, const std::vector<std::string>& components) {
  const std::string name = "reaction forces of '" + joint + "'";
  int element = -1;
  for (int k = 0; k < model.num_constraints(); ++k)
    if (model.constraint(k).name() == joint) element = k;
  if (element < 0) {
    std::string known;
    for (int k = 0; k < model.num_constraints(); ++k)
      known += (known.empty() ? "" : ", ") + model.constraint(k).name();
    throw common::InputError("cost term '" + name + "'",
                          "unknown joint '" + joint + "' (known: " + known + ")");
  }
  const auto suffixes = model.constraint(element).multiplier_suffixes();
  const std::vector<int> local = LookUp(suffixes, components, "component of '" + joint + "'", name);
  std::vector<int> idx;
  for (int i : local) idx.push_back(model.constraint_offset(element) + i);
  return MakeTerm<RunningTerm>(name, Variable::kMultiplier, idx,
                               Eigen::VectorXd::Constant(1, weight), Eigen::VectorXd());
}

RunningTerm AllReactionSquares(const dae::DescriptorModel& model, double weight) {
  std::vector<int> idx;
  for (int i = 0; i < model.nlambda(); ++i) idx.push_back(i);
  return MakeTerm<RunningTerm>("reaction forces", Variable::kMultiplier, idx,
                               Eigen::VectorXd::Constant(1, weight), Eigen::VectorXd());
}

RunningTerm CoordinateTracking(const dae::DescriptorModel& model,
                               const std::vector<std::string>& coordinates,
                               const Eigen::VectorXd& weights, const Eigen::VectorXd& targets) {
  const std::string name = "coordinate tracking";
  return MakeTerm<RunningTerm>(name, Variable::kCoordinate,
                               LookUp(model.coordinate_names(), coordinates, "coordinate", name),
                               weights, targets);
}

RunningTerm VelocityTracking(const dae::DescriptorModel& model,
                             const std::vector<std::string>& velocities,
                             const Eigen::VectorXd& weights, const Eigen::VectorXd& targets) {
  const std::string name = "velocity tracking";
  return MakeTerm<RunningTerm>(name, Variable::kVelocity,
                               LookUp(model.velocity_names(), velocities, "velocity", name),
                               weights, targets);
}

TerminalTerm TerminalCoordinates(const dae::DescriptorModel& model,
                                 const std::vector<std::string>& coordinates,
                                 const Eigen::VectorXd& weights, const Eigen::VectorXd& targets) {
  const std::string name = "terminal coordinates";
  return MakeTerm<TerminalTerm>(name, Variable::kCoordinate,
                                LookUp(model.coordinate_names(), coordinates, "coordinate", name),
                                weights, targets);
}

TerminalTerm TerminalVelocities(const dae::DescriptorModel& model,
                                const std::vector<std::string>& velocities,
                                const Eigen::VectorXd& weights, const Eigen::VectorXd& targets) {
  const std::string name = "terminal velocities";
  return MakeTerm<TerminalTerm>(name, Variable::kVelocity,
                                LookUp(model.velocity_names(), velocities, "velocity", name),
                                weights, targets);
}

void ValidateTerm(const RunningTerm& term, int nq, int nlambda, int nu) {
  CheckCommon(term.name, term.variable, term.indices, term.weights, term.targets,
              SizeOf(term.variable, nq, nlambda, nu));
}

void ValidateTerm(const TerminalTerm& term, int nq) {
  if (term.variable != Variable::kCoordinate && term.variable != Variable::kVelocity)
    throw common::InputError("cost term '" + term.name + "'",
                          "a terminal term penalises coordinates or velocities, not " +
                              std::string(VariableName(term.variable)) + "s");
  CheckCommon(term.name, term.variable, term.indices, term.weights, term.targets, nq);
}

CostFunctional::CostFunctional(std::vector<RunningTerm> running,
                               std::vector<TerminalTerm> terminal, int nq, int nlambda, int nu)
    : running_(std::move(running)), terminal_(std::move(terminal)), nq_(nq), nlambda_(nlambda),
      nu_(nu) {
  for (const auto& t : running_) {
    ValidateTerm(t, nq, nlambda, nu);
    if (t.variable == Variable::kMultiplier && t.weights.maxCoeff() > 0.0) depends_on_lambda_ = true;
  }
  for (const auto& t : terminal_) ValidateTerm(t, nq);
}

namespace {
const Eigen::VectorXd& Pick(Variable var, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                            const Eigen::VectorXd& lambda, const Eigen::VectorXd& u) {
  switch (var) {
    case Variable::kCoordinate: return q;
    case Variable::kVelocity: return v;
    case Variable::kMultiplier: return lambda;
    case Variable::kControl: return u;
  }
  return u;
}
}  // namespace

void CostFunctional::AddGeneral(RunningFunction f) {
  general_.push_back(std::move(f));
  depends_on_lambda_ = true;
}

double CostFunctional::Running(const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                               const Eigen::VectorXd& lambda, const Eigen::VectorXd& u) const {
  double g = 0.0;
  for (const RunningFunction& f : general_) g += f(q, v, lambda, u, nullptr, nullptr, nullptr, nullptr);
  for (const auto& t : running_) {
    const Eigen::VectorXd& x = Pick(t.variable, q, v, lambda, u);
    for (size_t i = 0; i < t.indices.size(); ++i) {
      const double d = x[t.indices[i]] - Target(t.targets, i);
      g += 0.5 * t.weights[i] * d * d;
    }
  }
  return g;
}

void CostFunctional::RunningGradient(const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                                     const Eigen::VectorXd& lambda, const Eigen::VectorXd& u,
                                     Eigen::VectorXd* g_q, Eigen::VectorXd* g_v,
                                     Eigen::VectorXd* g_lambda, Eigen::VectorXd* g_u) const {
  if (g_q) g_q->setZero(nq_);
  if (g_v) g_v->setZero(nq_);
  if (g_lambda) g_lambda->setZero(nlambda_);
  if (g_u) g_u->setZero(nu_);
  for (const auto& t : running_) {
    Eigen::VectorXd* out = nullptr;
    switch (t.variable) {
      case Variable::kCoordinate: out = g_q; break;
      case Variable::kVelocity: out = g_v; break;
      case Variable::kMultiplier: out = g_lambda; break;
      case Variable::kControl: out = g_u; break;
    }
    if (!out) continue;
    const Eigen::VectorXd& x = Pick(t.variable, q, v, lambda, u);
    for (size_t i = 0; i < t.indices.size(); ++i)
      (*out)[t.indices[i]] += t.weights[i] * (x[t.indices[i]] - Target(t.targets, i));
  }
  if (general_.empty()) return;
  Eigen::VectorXd a, b, c, d;
  for (const RunningFunction& f : general_) {
    f(q, v, lambda, u, &a, &b, &c, &d);
    if (g_q) *g_q += a;
    if (g_v) *g_v += b;
    if (g_lambda) *g_lambda += c;
    if (g_u) *g_u += d;
  }
}

Eigen::VectorXd CostFunctional::LambdaGradientRate(
    const Eigen::VectorXd& q, const Eigen::VectorXd& v, const Eigen::VectorXd& lambda,
    const Eigen::VectorXd& u, const Eigen::VectorXd& v_dot, const Eigen::VectorXd& lambda_dot,
    const Eigen::VectorXd& u_dot, double step) const {
  Eigen::VectorXd out = LambdaGradientRate(lambda_dot);
  if (general_.empty()) return out;
  const Eigen::VectorXd ud = u_dot.size() ? u_dot : Eigen::VectorXd::Zero(u.size());
  Eigen::VectorXd gp, gm;
  for (const RunningFunction& f : general_) {
    f(q + step * v, v + step * v_dot, lambda + step * lambda_dot, u + step * ud, nullptr,
      nullptr, &gp, nullptr);
    f(q - step * v, v - step * v_dot, lambda - step * lambda_dot, u - step * ud, nullptr,
      nullptr, &gm, nullptr);
    out += (gp - gm) / (2.0 * step);
  }
  return out;
}

Eigen::VectorXd CostFunctional::LambdaGradientRate(const Eigen::VectorXd& lambda_dot) const {
  Eigen::VectorXd out = Eigen::VectorXd::Zero(nlambda_);
  for (const auto& t : running_) {
    if (t.variable != Variable::kMultiplier) continue;
    for (size_t i = 0; i < t.indices.size(); ++i)
      out[t.indices[i]] += t.weights[i] * lambda_dot[t.indices[i]];
  }
  return out;
}

double CostFunctional::Terminal(const Eigen::VectorXd& q, const Eigen::VectorXd& v) const {
  double h = 0.0;
  for (const auto& t : terminal_) {
    const Eigen::VectorXd& x = t.variable == Variable::kCoordinate ? q : v;
    for (size_t i = 0; i < t.indices.size(); ++i) {
      const double d = x[t.indices[i]] - Target(t.targets, i);
      h += 0.5 * t.weights[i] * d * d;
    }
  }
  return h;
}

void CostFunctional::TerminalGradient(const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                                      Eigen::VectorXd* h_q, Eigen::VectorXd* h_v) const {
  if (h_q) h_q->setZero(nq_);
  if (h_v) h_v->setZero(nq_);
  for (const auto& t : terminal_) {
    Eigen::VectorXd* out = t.variable == Variable::kCoordinate ? h_q : h_v;
    if (!out) continue;
    const Eigen::VectorXd& x = t.variable == Variable::kCoordinate ? q : v;
    for (size_t i = 0; i < t.indices.size(); ++i)
      (*out)[t.indices[i]] += t.weights[i] * (x[t.indices[i]] - Target(t.targets, i));
  }
}

}  // namespace ocp
