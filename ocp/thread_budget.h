// Threads a process lends to its solves. `dmoc batch --jobs N` runs its jobs on a budget of N
// (each running job holds one thread), `dmoc solve --threads N` its one solve on N; a solve
// borrows a free thread for the independent backward solves of its Gauss-Newton model
// (OcpObjective::GaussNewton), so the last job of a batch uses the core the finished ones
// left idle. Thread-safe; a budget of 1 lends nothing.
#pragma once

#include <atomic>

namespace ocp {

class ThreadBudget {
 public:
  explicit ThreadBudget(int threads);  // threads >= 1, else common::InputError
  ThreadBudget(const ThreadBudget&) = delete;
  ThreadBudget& operator=(const ThreadBudget&) = delete;

  // One thread, if one is free (never waits); Release() gives it back.
  bool TryAcquire();
  void Release();
  int capacity() const { return capacity_; }
  int free_threads() const { return free_.load(); }

  // Holds one thread for its lifetime when it could take one (held() says whether it did).
  class Lease {
   public:
    explicit Lease(ThreadBudget* budget) : budget_(budget && budget->TryAcquire() ? budget : nullptr) {}
    ~Lease() {
      if (budget_) budget_->Release();
    }
    Lease(const Lease&) = delete;
    Lease& operator=(const Lease&) = delete;
    bool held() const { return budget_ != nullptr; }

   private:
    ThreadBudget* budget_;
  };

 private:
  const int capacity_;
  std::atomic<int> free_;
};

}  // namespace ocp
