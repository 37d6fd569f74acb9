// The two mechanism design problems of docs/mechanism-design.md §5, built in code:
//   DS-1  four-bar path generator: minimise the largest deviation b9 of the coupler point P from
//         the line y = 0 over 19 grid points of the crank angle, subject to P's travel, the crank
//         conditions and bounds;
//   DS-5  dynamic balancing of a four-bar by a counterweight on the rocker: minimise the RMS
//         shaking force over one revolution subject to the RMS bearing forces at joints 1 and 4
//         staying within 1.25 times the unbalanced mechanism's.
// The data, variable names and start designs are those of the spec.
#pragma once

#include <string>

#include "design/design_problem.h"

namespace design {

// The DS-1 mechanism of the design b (9 variables). Points "P" (coupler point), joints "O2", "A",
// "B", "O4", driver "crank".
MechanismDefinition Ds1Mechanism();
DesignProblem Ds1Problem();

// The DS-5 mechanism (3 variables: counterweight mass, -x and y on the rocker). Joints "O2" (joint
// 1), "A", "B", "O4" (joint 4), driver "crank" at omega = 10 pi rad/s.
MechanismDefinition Ds5Mechanism();
constexpr double kDs5Omega = 31.415926535897932;  // 10 pi rad/s
// grid_points: the periodic trapezoid rule over one revolution.
DesignProblem Ds5Problem(int grid_points = 72);
// (F1)_RMS, (F4)_RMS, (F_s)_RMS of the DS-5 mechanism at design b.
struct Ds5Forces {
  double f1 = 0.0, f4 = 0.0, shaking = 0.0;
};
Ds5Forces Ds5RmsForces(const Eigen::VectorXd& b, int grid_points = 72);

// The problem of that id ("DS-1", "DS-5"); throws common::InputError for another.
DesignProblem CatalogueProblem(const std::string& id);

}  // namespace design
