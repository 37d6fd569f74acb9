// Numbers in messages (errors, stop reasons), formatted the same way in every layer.
#pragma once

#include <cstdio>
#include <string>

namespace common {

// "%.6g" (or as many significant digits as asked): a time or a value that locates a failure
// ("at t = 0.435").
inline std::string FormatShort(double x, int digits = 6) {
  char buffer[40];
  std::snprintf(buffer, sizeof(buffer), "%.*g", digits, x);
  return buffer;
}

// "%.3e": a tolerance, a norm or a duration compared against a limit.
inline std::string FormatScientific(double x) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.3e", x);
  return buffer;
}

}  // namespace common
