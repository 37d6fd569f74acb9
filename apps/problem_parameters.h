// The `parameters:` section of a problem file: named numbers that every expression of the file
// may use, evaluated lazily so that a parameter may use any other one, in any order, with a
// clear message for a circular definition.
#pragma once

#include <map>
#include <string>
#include <utility>
#include <vector>

#include "apps/expression.h"
#include "apps/spec_node.h"

namespace apps {

class ProblemParameters {
 public:
  ProblemParameters();
  ProblemParameters(const ProblemParameters&) = delete;
  ProblemParameters& operator=(const ProblemParameters&) = delete;

  // Resolves the parameters' names (for the expressions of every section).
  const ExpressionScope* scope() const { return &scope_; }

  // Takes the entries of the section; fails for a name that cannot be a parameter.
  void Read(const SpecNode& node);
  // Every parameter's value, in file order.
  std::vector<std::pair<std::string, double>> EvaluateAll();

 private:
  bool Resolve(const std::string& name, double* value);

  std::vector<std::pair<std::string, SpecNode>> raw_;
  std::map<std::string, double> values_;
  std::vector<std::string> open_;  // being evaluated, outermost first
  ExpressionScope scope_;
};

}  // namespace apps
