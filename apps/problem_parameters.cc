#include "apps/problem_parameters.h"

namespace apps {

ProblemParameters::ProblemParameters() {
  scope_.resolve = [this](const std::string& name, double* value) {
    return Resolve(name, value, true);
  };
  scope_.names = [this]() {
    std::vector<std::string> names;
    for (const auto& entry : raw_) names.push_back(entry.first);
    for (const auto& entry : variables_) names.push_back(entry.first);
    return names;
  };
  dual_scope_.resolve = [this](const std::string& name, design::Dual* value) {
    return ResolveDual(name, value);
  };
  dual_scope_.names = scope_.names;
}

void ProblemParameters::SetVariables(const std::vector<std::pair<std::string, double>>& values) {
  variables_ = values;
}

void ProblemParameters::SeedTangent(const std::string& variable) {
  seed_ = variable;
  duals_.clear();
  tangents_.clear();
  scope_.dual = &dual_scope_;
  scope_.tangents = &tangents_;
}

bool ProblemParameters::ResolveDual(const std::string& name, design::Dual* value) {
  for (const auto& [key, v] : variables_) {
    if (key == name) {
      *value = design::Dual(v, key == seed_ ? 1.0 : 0.0);
      return true;
    }
  }
  const auto done = duals_.find(name);
  if (done != duals_.end()) {
    *value = done->second;
    return true;
  }
  for (const auto& [key, node] : raw_) {
    if (key != name) continue;
    // The double pass has evaluated (and checked) every parameter that is used.
    *value = EvaluateExpression(node.yaml().Scalar(), dual_scope_);
    duals_[name] = *value;
    return true;
  }
  return false;
}

void ProblemParameters::Read(const SpecNode& node) {
  for (const auto& [name, value] : node.Entries()) {
    if (!IsValidParameterName(name)) {
      value.Fail("'" + name + "' cannot be a parameter name (" +
                 (name == "pi" ? "pi is built in"
                               : "use letters, digits and _, not a function name") +
                 ")");
    }
    if (name == "t") value.Fail("'t' is reserved for time (in control.initial_guess)");
    raw_.emplace_back(name, value);
  }
}

std::vector<std::pair<std::string, double>> ProblemParameters::EvaluateAll() {
  std::vector<std::pair<std::string, double>> out;
  for (const auto& entry : raw_) {
    double value = 0.0;
    Resolve(entry.first, &value, false);
    out.emplace_back(entry.first, value);
  }
  return out;
}

std::vector<std::string> ProblemParameters::Unused() const {
  std::set<std::string> reached;
  std::vector<std::string> todo(used_.begin(), used_.end());
  while (!todo.empty()) {
    const std::string name = todo.back();
    todo.pop_back();
    if (!reached.insert(name).second) continue;
    const auto edges = uses_.find(name);
    if (edges != uses_.end()) todo.insert(todo.end(), edges->second.begin(), edges->second.end());
  }
  std::vector<std::string> unused;
  for (const auto& entry : raw_) {
    if (!reached.count(entry.first)) unused.push_back(entry.first);
  }
  return unused;
}

bool ProblemParameters::Resolve(const std::string& name, double* value, bool is_use) {
  for (const auto& [key, v] : variables_) {
    if (key == name) {
      *value = v;
      return true;
    }
  }
  bool known = false;
  for (const auto& entry : raw_) known = known || entry.first == name;
  if (!known) return false;
  if (is_use) {
    if (open_.empty()) {
      used_.insert(name);
    } else {
      uses_[open_.back()].insert(name);
    }
  }
  const auto done = values_.find(name);
  if (done != values_.end()) {
    *value = done->second;
    return true;
  }
  for (const auto& [key, node] : raw_) {
    if (key != name) continue;
    for (const std::string& open : open_) {
      if (open == name) {
        std::string chain;
        for (const std::string& o : open_) chain += o + " -> ";
        node.Fail("circular definition (" + chain + name + ")");
      }
    }
    open_.push_back(name);
    *value = node.Number();
    open_.pop_back();
    values_[name] = *value;
    break;
  }
  return true;
}

}  // namespace apps
