// The figure of a run's constraints, constraints.<png|pdf|svg> beside the trajectory figures
// (--plot of simulate, solve, reference): one panel per constraint of the file with its
// function g along the trajectory (trajectory.csv's column constraint.<name>), its bounds as
// dashed lines, the kind in the title (a terminal constraint binds at tf only, a path
// constraint at every t) and g's unit where the expression is one quantity of the model (a
// coordinate, velocity, multiplier, input, t, or the magnitude of a revolute joint's force), else
// the expression itself as the axis label.
#pragma once

#include <string>
#include <vector>

#include "apps/outputs.h"
#include "apps/plot.h"
#include "apps/problem_spec.h"

namespace apps {

// The unit of constraint c's expression ("rad", "N", ...): that of the one quantity it equals up
// to sign and an added constant, whatever the parameters' values; empty otherwise.
std::string ConstraintUnit(const ProblemSpec& spec, const ConstraintSpec& c);

// The figure: t the output times, columns as ConstraintColumns gives them (named
// constraint.<name>; a constraint without its column is left out), panels in the file's order.
Figure ConstraintFigure(const ProblemSpec& spec, const std::vector<double>& t,
                        const ExtraColumns& columns, const std::string& title);

// Writes dir/constraints.<ext>; returns its path, or "" when the file has no constraints.
std::string WriteConstraintPlot(const std::string& dir, const ProblemSpec& spec,
                                const std::vector<double>& t, const ExtraColumns& columns,
                                const std::string& title, ImageFormat format);

}  // namespace apps
