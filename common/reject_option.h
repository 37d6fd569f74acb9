// The one-line refusal of an options struct's Validate: "owner.name = value: requirement".
#pragma once

#include <sstream>
#include <string>

namespace common {

// Writes "owner.name = value: requirement" into *error (when given) and returns false, so that
// each check in a Validate is one line: `if (!(x > 0)) return Reject(error, ...);`.
template <typename T>
bool Reject(std::string* error, const char* owner, const char* name, const T& value,
                  const char* requirement) {
  if (error) {
    std::ostringstream s;
    s << owner << "." << name << " = " << value << ": " << requirement;
    *error = s.str();
  }
  return false;
}

}  // namespace common
