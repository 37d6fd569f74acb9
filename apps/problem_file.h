// Reading a problem file (YAML; JSON is accepted as the YAML subset it is) into a ProblemSpec.
// The format is documented in apps/PROBLEM_FORMAT.md. Reading is strict: unknown keys,
// missing fields, wrong types, unknown names, non-positive masses and inertias, tf <= t0, NaN or
// Inf all throw common::InputError with where = "<file>: <dotted path>".
#pragma once

#include <map>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "apps/problem_spec.h"

namespace apps {

// Loads `file`, applies the `--set` overrides (overrides.h) and expands the repeated entries
// (repeat_expansion.h: parameter overrides before the expansion, the others after), parses.
ProblemSpec ReadProblemFile(const std::string& file, const std::vector<std::string>& overrides);
// The same, keeping the resolved tree (overrides applied, repeats expanded) in *tree, so that
// the file can be read again at other values of its design variables (ParseProblem below).
ProblemSpec ReadProblemFile(const std::string& file, const std::vector<std::string>& overrides,
                            YAML::Node* tree);

// Loads a YAML file; throws common::InputError for a missing file or a syntax error (with line and
// column).
YAML::Node LoadYamlFile(const std::string& file);

// Parses an already loaded (and overridden) tree; `file` names it in messages.
ProblemSpec ParseProblem(const YAML::Node& root, const std::string& file);

// Reading at other values of the design variables (`variables:`), and the parameter
// sensitivities: the derivative of every number the file gives with respect to one variable.
struct ParseOptions {
  const std::vector<double>* variable_values = nullptr;  // in file order (null: their start)
  std::string tangent_of;                        // a variable's name (empty: no tangents)
  std::map<std::string, double>* tangents = nullptr;  // path -> d(number)/d(variable)
};
ProblemSpec ParseProblemWith(const YAML::Node& root, const std::string& file,
                             const ParseOptions& options);

}  // namespace apps
