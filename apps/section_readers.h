// The readers of a problem file's sections (format: apps/PROBLEM_FORMAT.md), run by
// ParseProblem (problem_file.h) in this order, each on its top-level keys:
//   model    bodies, joints, forces, inputs, initial_state   (model_section.cc)
//   control  horizon, control                                (control_section.cc)
//   cost     cost                                            (cost_section.cc)
//   solver   solver, driven by the field tables of option_tables.h (solver_section.cc)
//   constraints  constraints (constraint_section.cc; sets the constrained default method)
// A later section may use the names an earlier one put into the spec (the cost's inputs and
// joints, the control's inputs). A new section (a design section, say) is one more reader here
// and one more line in ParseProblem. Every reader fails with common::InputError naming the file
// and the dotted path (spec_node.h).
#pragma once

#include <string>
#include <vector>

#include "apps/problem_parameters.h"
#include "apps/problem_spec.h"
#include "apps/spec_node.h"

namespace apps {

// The top level of one problem file, as the section readers see it.
class ProblemFileTop {
 public:
  ProblemFileTop(const SpecNode& root, const ProblemParameters& parameters)
      : root_(root), parameters_(parameters) {}
  const std::string& file() const { return root_.file(); }
  bool Has(const std::string& key) const { return root_.Has(key); }
  // The entry `key` (failing when it is missing), its expressions resolved with the parameters.
  SpecNode At(const std::string& key) const;
  // The entry, or an empty map with that path when the file leaves it out.
  SpecNode AtOrEmpty(const std::string& key) const;
  const ExpressionScope* scope() const { return parameters_.scope(); }

 private:
  const SpecNode& root_;
  const ProblemParameters& parameters_;
};

void ReadModelSection(const ProblemFileTop& top, ProblemSpec* spec);
void ReadControlSection(const ProblemFileTop& top, ProblemSpec* spec);
void ReadCostSection(const ProblemFileTop& top, ProblemSpec* spec);
void ReadSolverSection(const ProblemFileTop& top, ProblemSpec* spec);
void ReadConstraintSection(const ProblemFileTop& top, ProblemSpec* spec);

// ---- Checks the readers share ----
// A name that can stand in dotted paths and column headers: letters, digits and _, starting
// with a letter or _; `what` says whose ("body").
void CheckName(const SpecNode& where, const std::string& name, const std::string& what);
// Fails with a "did you mean" unless name is one of known.
void CheckKnown(const SpecNode& where, const std::string& name,
                const std::vector<std::string>& known, const std::string& what);

}  // namespace apps
