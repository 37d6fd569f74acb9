// The explicit derivatives of a file's terminal constraints (one per terminal entry of
// spec.constraints; the path and integral ones: BuildProblemTangent) for the co-design and free-final-
// time sensitivities (docs/free-time-and-codesign.md §5): ocp::TerminalConstraintTangent of
// each ConstraintSpec, at a fixed end state. A constraint's function is its compiled expression
// over the slots [q, v, t, constants] (apps/constraint_section.cc), differentiated in dual mode
// with the constants' or t's derivative seeded; its bounds' derivatives are those recorded for
// their numbers (ParseOptions::tangents, under "<path>.equals", ".lower", ".upper").
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "apps/problem_spec.h"
#include "ocp/problem/problem_tangent.h"

namespace apps {

// Along design variable `variable`: tangent(path) is the recorded derivative of the number at
// path (0 when none); a constant's derivative is 1 for the variable itself, else that of the
// parameter behind it ("parameters.<name>").
std::vector<ocp::TerminalConstraintTangent> ConstraintTangents(
    const ProblemSpec& spec, const std::function<double(const std::string&)>& tangent,
    const std::string& variable);

// Along tf (the expressions' t; the bounds cannot use t).
std::vector<ocp::TerminalConstraintTangent> FinalTimeConstraintTangents(const ProblemSpec& spec);

}  // namespace apps
