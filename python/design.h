// dmoc.DesignProblem and dmoc.DesignResult: design files (docs/mechanism-design.md) from
// Python, through the library of `dmoc design` and `dmoc check` (apps/design_core.h).
#pragma once

#include <pybind11/pybind11.h>

#include <string>
#include <vector>

namespace dmoc_python {

// Reads the design file with the --set assignments: a dmoc.DesignProblem.
pybind11::object LoadDesign(const std::string& file, const std::vector<std::string>& overrides);

void DefineDesign(pybind11::module_& m);

}  // namespace dmoc_python
