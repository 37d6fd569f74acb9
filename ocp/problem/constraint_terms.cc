#include "ocp/problem/constraint_terms.h"

#include <cmath>
#include <set>
#include <string>

#include "common/input_error.h"

namespace ocp {

namespace {

template <class C>
void ValidateCommon(const C& c, std::set<std::string>* names) {
  if (c.name.empty()) throw common::InputError("constraint", "empty name");
  const std::string where = "constraint '" + c.name + "'";
  if (!names->insert(c.name).second) throw common::InputError(where, "defined twice");
  if (!c.g) throw common::InputError(where, "no function");
  if (std::isnan(c.lower) || std::isnan(c.upper))
    throw common::InputError(where, "a bound is NaN");
  if (c.lower > c.upper)
    throw common::InputError(where, "lower bound above the upper bound (contradictory bounds)");
  if (c.lower == -INFINITY && c.upper == INFINITY)
    throw common::InputError(where, "no bound: give equals, lower or upper");
  if (std::isinf(c.lower) && c.lower == c.upper)
    throw common::InputError(where, "an equality with an infinite value");
}

}  // namespace

void ValidateConstraints(const std::vector<TerminalConstraint>& constraints,
                         const std::vector<PathConstraint>& path, int intervals,
                         const std::vector<IntegralConstraint>& integral) {
  std::set<std::string> names;
  for (const IntegralConstraint& c : integral) ValidateCommon(c, &names);
  for (const TerminalConstraint& c : constraints) ValidateCommon(c, &names);
  for (const PathConstraint& c : path) {
    ValidateCommon(c, &names);
    const std::string where = "constraint '" + c.name + "'";
    if (c.grid < 0) throw common::InputError(where, "grid must be >= 0");
    if (!(c.aggregate_rho >= 0.0) || !std::isfinite(c.aggregate_rho))
      throw common::InputError(where, "the aggregate's rho must be a finite number > 0");
    if (!c.aggregated()) continue;
    if (c.equality())
      throw common::InputError(where, "an equality cannot be aggregated (KS bounds one side)");
    const int points = (c.grid > 0 ? c.grid : intervals) + 1;
    if (c.windows < 1 || (intervals > 0 && c.windows > points))
      throw common::InputError(where, "windows must be between 1 and the grid's " +
                                          std::to_string(points) + " points, got " +
                                          std::to_string(c.windows));
  }
}

}  // namespace ocp
