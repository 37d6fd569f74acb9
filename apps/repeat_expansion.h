// Repeated entries in problem files (apps/PROBLEM_FORMAT.md "Repeated entries"): a map key or a
// list item of the form `TEMPLATE for i in FIRST..LAST` stands for one entry per integer i from
// FIRST to LAST (none when LAST < FIRST), and `$i`, `$(expr)` or `${expr}` inside the template
// (its key and everything under it) is replaced by the integer value of the expression of the
// indices and the file's parameters. A list item that is a one-entry map `for i in A..B: ITEM`
// repeats ITEM. Templates nest; an index may be used in the ranges of inner repeats.
//
// The expansion works on the YAML tree, before any section is read, so every reader sees plain
// entries (link1, link2, ...). A message about a generated entry is mapped back to the file as
// written: "ch-8.yaml: bodies.link7.mass" becomes "ch-8.yaml: bodies.link$i (i = 7): mass".
#pragma once

#include <yaml-cpp/yaml.h>

#include <functional>
#include <set>
#include <string>
#include <vector>

#include "apps/problem_spec.h"

namespace apps {

class RepeatExpansion {
 public:
  // Expands every repeat of `root` (the `parameters` section is copied as it is: it defines the
  // ranges). Throws common::InputError("<file>: <template path>", ...) on a malformed repeat, a
  // range or substitution that is not an integer, an unknown name, a generated key that collides
  // with another, or more than kMaxInstances generated entries in the file (a guard against a
  // typo such as N = 1e9, which would otherwise exhaust the memory).
  RepeatExpansion(const YAML::Node& root, const std::string& file);

  const YAML::Node& tree() const { return tree_; }
  // `where` of a message about the expanded tree ("<file>: <path>"), naming the template and
  // its indices when the path lies in a generated entry; any other `where` is returned as is.
  std::string WrittenWhere(const std::string& where) const;

  // The parameters the ranges and substitutions used (so the section reader does not call
  // them unused).
  const std::set<std::string>& used_parameters() const { return used_parameters_; }

  static constexpr long kMaxInstances = 100000;

  // Where an expanded path came from: its written path, split at the innermost repeated
  // template (head, with the indices' values) and the rest under it (tail).
  struct Origin {
    std::string expanded, head, bindings, tail;
  };

 private:
  std::string file_;
  YAML::Node tree_;
  std::vector<Origin> origins_;
  std::set<std::string> used_parameters_;
};

// The tree a problem file is read from: the `--set` overrides of parameters applied before the
// expansion (so that `--set parameters.N=8` changes the ranges), the others after it (so that
// `--set bodies.link3.mass=2` may name a generated entry), each group in the given order.
struct ResolvedProblemTree {
  RepeatExpansion expansion;
  YAML::Node tree;  // expanded, every override applied
};
ResolvedProblemTree ResolveProblemTree(YAML::Node root, const std::string& file,
                                       const std::vector<std::string>& overrides);

// Resolves the tree, then `parse` reads it; an common::InputError it throws about a generated
// entry is rethrown naming the template and its indices. Parameters the expansion used are
// removed from the spec's unused_parameters.
ProblemSpec ExpandAndParse(
    YAML::Node root, const std::string& file, const std::vector<std::string>& overrides,
    const std::function<ProblemSpec(const YAML::Node&, const std::string&)>& parse);

}  // namespace apps
