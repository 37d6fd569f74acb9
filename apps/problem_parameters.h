// The `parameters:` section of a problem file: named numbers that every expression of the file
// may use, evaluated lazily so that a parameter may use any other one, in any order, with a
// clear message for a circular definition. Records which parameters the rest of the file uses,
// so that one nothing uses (a typo, a leftover) can be reported.
#pragma once

#include <map>
#include <set>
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

  // Resolves the parameters' names (for the expressions of every section); each use counts.
  const ExpressionScope* scope() const { return &scope_; }

  // Takes the entries of the section; fails for a name that cannot be a parameter.
  void Read(const SpecNode& node);
  // Every parameter's value, in file order (evaluating them is not a use).
  std::vector<std::pair<std::string, double>> EvaluateAll();
  // The parameters no expression outside the section uses, directly or through other
  // parameters that are used, in file order.
  std::vector<std::string> Unused() const;

  // The design variables (`variables:`) with their current values: names every expression may
  // use like parameters (a parameter may use them too). Before the first evaluation.
  void SetVariables(const std::vector<std::pair<std::string, double>>& values);
  // Parameter sensitivities: from now on every number read in scope() records its derivative
  // with respect to `variable` (one of the variables) in tangents() (see ExpressionScope).
  void SeedTangent(const std::string& variable);
  const std::map<std::string, double>& tangents() const { return tangents_; }

 private:
  bool Resolve(const std::string& name, double* value, bool is_use);
  bool ResolveDual(const std::string& name, design::Dual* value);

  std::vector<std::pair<std::string, SpecNode>> raw_;
  std::map<std::string, double> values_;
  std::vector<std::string> open_;  // being evaluated, outermost first
  std::set<std::string> used_;     // used by an expression outside the section
  std::map<std::string, std::set<std::string>> uses_;  // parameter -> the parameters it uses
  ExpressionScope scope_;
  std::vector<std::pair<std::string, double>> variables_;
  std::string seed_;
  std::map<std::string, design::Dual> duals_;
  DualExpressionScope dual_scope_;
  std::map<std::string, double> tangents_;
};

}  // namespace apps
