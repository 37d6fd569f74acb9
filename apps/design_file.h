// Design files (docs/mechanism-design.md "The design file"): a YAML file whose top-level key is
// `design:` describes a driven mechanism whose data are expressions over design variables, the
// input grid, and the cost and constraints of the design problem. ReadDesignFile turns it into a
// design::DesignProblem whose mechanism and functionals evaluate the file's expressions with
// doubles or with dual numbers (exact derivatives with respect to the design).
#pragma once

#include <string>
#include <vector>

#include "design/design_problem.h"

namespace apps {

// True when the file's top level is a map with the key `design` (a design file, not a control
// problem). Throws common::InputError when the file cannot be read.
bool IsDesignFile(const std::string& file);

// Reads and checks the file after applying the --set overrides (paths as in control files:
// design.variables.b1.start=2). Throws common::InputError "<file>: <path>: <what>" for bad input,
// including a start design that cannot be assembled.
design::DesignProblem ReadDesignFile(const std::string& file,
                                     const std::vector<std::string>& overrides = {});

}  // namespace apps
