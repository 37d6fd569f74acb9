// Design files (docs/mechanism-design.md "The design file"): a YAML file whose top-level key is
// `design:` describes a driven mechanism whose data are expressions over design variables, the
// input grid, and the cost and constraints of the design problem. ReadDesignFile turns it into a
// design::DesignProblem whose mechanism and functionals evaluate the file's expressions with
// doubles or with dual numbers (exact derivatives with respect to the design).
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "design/design_problem.h"

namespace apps {

// True when the file's top level is a map with the key `design` (a design file, not a control
// problem). Throws common::InputError when the file cannot be read.
bool IsDesignFile(const std::string& file);

// What a design file says beyond the problem, for its figures: the reference design (empty when
// the file gives none) and the optional `plot:` section.
struct DesignFileExtras {
  Eigen::VectorXd reference_design;
  std::vector<Eigen::Vector2d> wanted_path;  // plot.wanted_path: a polyline in the plane
  bool si_units = false;                     // plot.units: si (lengths m, forces N, torques N m)
};

// Reads and checks the file after applying the --set overrides (paths as in control files:
// design.variables.b1.start=2). Throws common::InputError "<file>: <path>: <what>" for bad input,
// including a start design that cannot be assembled. Fills *extras when given.
design::DesignProblem ReadDesignFile(const std::string& file,
                                     const std::vector<std::string>& overrides = {},
                                     DesignFileExtras* extras = nullptr);

}  // namespace apps
