// A deadline that an IDAS callback can test cheaply, remembering the integration time at which
// it was first seen passed (for the message). Shared by the forward integrator and the adjoint
// solver; time_point::max() means none.
//
// Every deadline and time limit (Deadline, ocp's MinimizerMonitor and Solve's stages) reads the
// time through common::Now(): std::chrono::steady_clock, unless a ScopedClock has installed
// another source. Tests install one that advances by a fixed step per reading, so that a time
// limit is reached after a fixed amount of work whatever the machine's speed or load.
#pragma once

#include <atomic>
#include <chrono>

namespace common {

using TimePoint = std::chrono::steady_clock::time_point;
using NowFunction = TimePoint (*)();

namespace detail {
inline std::atomic<NowFunction> now_source{nullptr};  // null: the steady clock
}  // namespace detail

inline TimePoint Now() {
  const NowFunction now = detail::now_source.load(std::memory_order_acquire);
  return now ? now() : std::chrono::steady_clock::now();
}

// Installs `now` as the time source of Now() for its lifetime (process-wide, restoring the
// previous source after). For tests; `now` must be safe to call from any thread.
class ScopedClock {
 public:
  explicit ScopedClock(NowFunction now) : previous_(detail::now_source.exchange(now)) {}
  ~ScopedClock() { detail::now_source.store(previous_); }
  ScopedClock(const ScopedClock&) = delete;
  ScopedClock& operator=(const ScopedClock&) = delete;

 private:
  NowFunction previous_;
};

class Deadline {
 public:
  using TimePoint = common::TimePoint;

  void Set(TimePoint at) { at_ = at; }
  TimePoint at() const { return at_; }
  bool Passed() const { return at_ != TimePoint::max() && Now() > at_; }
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
