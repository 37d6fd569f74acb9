// dmoc design --plot: the figures of a design run (docs/mechanism-design.md "Figures").
#pragma once

#include <string>
#include <vector>

#include "apps/design_file.h"
#include "apps/plot.h"
#include "design/design_problem.h"

namespace apps {

// Writes into `dir`, with the format's extension:
//   mechanism  the final design drawn at five input values, each named point's path over the
//              input (final design solid, start dashed) and the file's plot.wanted_path, in the
//              plane with one length unit on both axes;
//   constraints  every grid-point constraint over the input at the final design (<= 0 holds);
//   forces     each joint's bearing force |(fx, fy)|, the shaking force (the resultant of the
//              forces the ground bearings take) and each driver's torque over the input: the
//              final design solid, the reference design (or, without one, the start) dashed.
// The paths and traces are analysed on a grid of 241 points over the problem's input range,
// started from the final analysis' first configuration (the same assembly branch). Returns the
// paths written; the constraints figure only when the problem has grid-point constraints.
std::vector<std::string> WriteDesignPlots(const std::string& dir, const design::DesignProblem& p,
                                          const DesignFileExtras& extras,
                                          const Eigen::VectorXd& final_design,
                                          const Eigen::VectorXd& final_q0, ImageFormat format);

}  // namespace apps
