#include "ocp/problem/constraint_terms.h"

#include <set>

#include "common/input_error.h"

namespace ocp {

void ValidateConstraints(const std::vector<TerminalConstraint>& constraints) {
  std::set<std::string> names;
  for (const TerminalConstraint& c : constraints) {
    if (c.name.empty()) throw common::InputError("constraint", "empty name");
    const std::string where = "constraint '" + c.name + "'";
    if (!names.insert(c.name).second) throw common::InputError(where, "defined twice");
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
}

}  // namespace ocp
