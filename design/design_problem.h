// A mechanism design problem: minimise psi_0(b) subject to psi_i(b) <= 0 (or = 0) and bounds,
// every psi a functional of design/functional.h (a grid-point functional contributes one
// constraint per grid point, a parametric constraint).
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "design/analysis.h"
#include "design/design_evaluation.h"
#include "design/functional.h"
#include "design/mechanism.h"

namespace design {

struct DesignConstraint {
  Functional functional;
  bool equality = false;  // psi = 0 instead of psi <= 0
};

struct DesignProblem {
  std::string id;
  MechanismDefinition mechanism;
  InputGrid grid;
  AnalysisOptions analysis;
  std::vector<std::string> variable_names;
  Eigen::VectorXd start, lower, upper;  // +-infinity: unbounded
  Functional cost = Functional::Design("none", [](const auto& b) { return b[0] * 0.0; });
  std::vector<DesignConstraint> constraints;
  // Typical sizes of the design variables for the gradient projection's metric W = diag(1/scale^2)
  // (empty: all 1).
  Eigen::VectorXd scale;

  int num_variables() const { return static_cast<int>(start.size()); }
  // Throws common::InputError naming the culprit: sizes, a start outside its bounds, a grid-point
  // cost, a design variable that nothing depends on (checked with exact derivatives at the start).
  void Check() const;
};

}  // namespace design
