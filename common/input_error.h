// The one exception type for invalid input (model data, problem files, options).
// Numerical trouble inside a solve is never thrown: it is a status in a Summary.
#pragma once

#include <stdexcept>
#include <string>

namespace common {

class InputError : public std::runtime_error {
 public:
  // `where` names the culprit: a file and path in it ("pd-2b.yaml: bodies.rod.mass"),
  // a joint ("joint 'pin'") or a body ("body 'rod'"). `what` says what is wrong.
  InputError(const std::string& where, const std::string& what)
      : std::runtime_error(where.empty() ? what : where + ": " + what), where_(where), what_(what) {}
  const std::string& where() const { return where_; }
  const std::string& problem() const { return what_; }

 private:
  std::string where_;
  std::string what_;
};

}  // namespace common
