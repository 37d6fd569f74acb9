#include "ocp/thread_budget.h"

#include <string>

#include "common/input_error.h"

namespace ocp {

namespace {

int Checked(int threads) {
  if (threads < 1)
    throw common::InputError("threads", "must be at least 1, got " + std::to_string(threads));
  return threads;
}

}  // namespace

ThreadBudget::ThreadBudget(int threads) : capacity_(Checked(threads)), free_(capacity_) {}

bool ThreadBudget::TryAcquire() {
  int free = free_.load();
  while (free > 0) {
    if (free_.compare_exchange_weak(free, free - 1)) return true;
  }
  return false;
}

void ThreadBudget::Release() { free_.fetch_add(1); }

}  // namespace ocp
