// What a constraint expression of a problem file is, found by evaluating it: at a fixed set of
// random points of every name it may use (coordinates, velocities, multipliers, inputs, t,
// variables; parameters at their values), compared with a candidate quantity sampled at the
// same points. An expression equal to a * candidate + b (a != 0) at all of them is taken to be
// that affine function: the reference maps constraints onto its own quantities this way, the
// constraint plots find the unit of an expression.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "apps/problem_spec.h"

namespace apps {

struct AffineFit {
  double a = 1.0, b = 0.0;
};

class ExpressionProbe {
 public:
  // vary_parameters: the parameters are drawn at random too (value + U(-1, 1) max(1, |value|)),
  // so that a fit holds only when it holds whatever their values (the unit of `l * rod.omega`
  // is not that of rod.omega, though l = 1).
  explicit ExpressionProbe(const ProblemSpec& spec, bool vary_parameters = false);
  // The expression at every sample point; throws ExpressionError (expression.h) when it does
  // not compile over the names.
  std::vector<double> Values(const std::string& text) const;
  // The samples of one name (a coordinate, velocity, multiplier, input, t or variable).
  std::vector<double> Column(const std::string& name) const;
  // |(J.fx, J.fy)| of the revolute joint `joint` at every sample point.
  std::vector<double> ForceNorm(const std::string& joint) const;
  // g = a c + b at every sample, a != 0 (relative tolerance 1e-9), if so.
  static std::optional<AffineFit> Fit(const std::vector<double>& g, const std::vector<double>& c);

 private:
  std::vector<std::string> names_;
  int sampled_ = 0;
  std::vector<std::vector<double>> samples_;
};

// The names of every joint's multipliers in model order: J.fx J.fy (revolute), J.fn J.m
// (translational), J.f (linear).
std::vector<std::string> MultiplierNames(const ProblemSpec& spec);

}  // namespace apps
