#include "apps/problem_parameters.h"

namespace apps {

ProblemParameters::ProblemParameters() {
  scope_.resolve = [this](const std::string& name, double* value) { return Resolve(name, value); };
  scope_.names = [this]() {
    std::vector<std::string> names;
    for (const auto& entry : raw_) names.push_back(entry.first);
    return names;
  };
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
    Resolve(entry.first, &value);
    out.emplace_back(entry.first, value);
  }
  return out;
}

bool ProblemParameters::Resolve(const std::string& name, double* value) {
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
    return true;
  }
  return false;
}

}  // namespace apps
