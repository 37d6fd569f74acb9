// A YAML node together with its dotted path in the file, for strict reading with messages of
// the form "<file>: <path>: <what is wrong>" (thrown as common::InputError). Paths use the same
// dotted form as `--set` (sequence items by index: cost.running.1.weight), so a path from a
// message can be pasted into an override.
#pragma once

#include <functional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <yaml-cpp/yaml.h>

#include "apps/expression.h"

namespace apps {

class SpecNode {
 public:
  // `file` prefixes messages; `scope` resolves names in expressions (may be empty).
  SpecNode(YAML::Node node, std::string file, std::string path, const ExpressionScope* scope);

  const std::string& path() const { return path_; }
  const std::string& file() const { return file_; }
  // "<file>: <path>" (just the file at the root).
  std::string where() const;
  [[noreturn]] void Fail(const std::string& what) const;

  bool IsMap() const { return node_.IsMap(); }
  bool IsSequence() const { return node_.IsSequence(); }
  bool IsScalar() const { return node_.IsScalar(); }
  bool IsNull() const { return node_.IsNull(); }
  const YAML::Node& yaml() const { return node_; }
  // "a map", "a list", "a scalar ('abc')", "empty".
  std::string Describe() const;

  // ---- maps ----
  // Fails unless this is a map whose keys are all in `allowed` (unknown keys get a "did you
  // mean"); duplicate keys fail too.
  void ExpectMap(const std::vector<std::string>& allowed) const;
  bool Has(const std::string& key) const;
  SpecNode Get(const std::string& key) const;  // fails when missing
  // Entries in file order; keys must be strings, duplicates fail. Fails unless a map.
  std::vector<std::pair<std::string, SpecNode>> Entries() const;

  // ---- lists ----
  std::vector<SpecNode> Items() const;  // fails unless a list

  // ---- scalars ----
  std::string String() const;  // a non-empty scalar
  // A number or an expression (expression.h), finite unless allow_infinite (then YAML's .inf,
  // -.inf and the words inf, -inf are accepted too).
  double Number(bool allow_infinite = false) const;
  double Positive() const;     // > 0
  double NonNegative() const;  // >= 0
  int Integer(int min_value) const;
  bool Bool() const;
  Eigen::Vector2d Vector2() const;  // a list of two numbers
  // A name or a list of names; "all" (when all is non-null) expands to *all.
  std::vector<std::string> Names(const std::vector<std::string>* all = nullptr) const;

  // Convenience: the value of an optional key, or the default.
  double Number(const std::string& key, double fallback) const;
  std::string String(const std::string& key, const std::string& fallback) const;

  // Evaluates this scalar with an extra scope (t in a time-dependent guess).
  double NumberIn(const ExpressionScope& scope) const;

 private:
  SpecNode Child(YAML::Node node, const std::string& key) const;

  YAML::Node node_;
  std::string file_;
  std::string path_;
  const ExpressionScope* scope_;
};

// Number formatting for messages: shortest round-trip form (-1, 0.5, 1e-08).
std::string FormatNumber(double value);

}  // namespace apps
