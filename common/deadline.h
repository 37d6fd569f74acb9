// A wall-clock deadline that an IDAS callback can test cheaply, remembering the integration time
// at which it was first seen passed (for the message). Shared by the forward integrator and the
// adjoint solver; time_point::max() means none.
#pragma once

#include <chrono>

namespace common {

class Deadline {
 public:
  using TimePoint = std::chrono::steady_clock::time_point;

  void Set(TimePoint at) { at_ = at; }
  TimePoint at() const { return at_; }
  bool Passed() const { return at_ != TimePoint::max() && std::chrono::steady_clock::now() > at_; }
  // Passed(), recording t as where it was hit when it is the first time since Reset.
  bool PassedAt(double t) {
    if (!Passed()) return false;
    if (!hit_) t_ = t;
    hit_ = true;
    return true;
  }
  void Reset() { hit_ = false; }
  bool hit() const { return hit_; }
  double t() const { return t_; }

 private:
  TimePoint at_ = TimePoint::max();
  bool hit_ = false;
  double t_ = 0.0;
};

}  // namespace common
