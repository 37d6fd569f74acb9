// Long C++ calls from Python: without the GIL, and a solve stopped by Ctrl-C
// (docs/python.md §3).
//
// A solve runs on the calling thread with the GIL released, so other Python threads run
// meanwhile. Called from the main thread while Python handles SIGINT (its default handler or
// one of the user's), a SigintCancel replaces the process's SIGINT handler for the duration:
// the signal sets the solve's stop flag (ocp::MinimizerOptions::cancel, read before every
// evaluation), an async-signal-safe atomic store, and is handed on to Python's handler once the
// solve has stopped (re-raised, then PyErr_CheckSignals: KeyboardInterrupt by default). Python
// runs signal handlers in the main thread only, so a solve in another thread is not
// interrupted, as any other Python code there is not.
#pragma once

#include <pybind11/pybind11.h>

#include <signal.h>

#include <atomic>
#include <utility>

namespace dmoc_python {

class SigintCancel {
 public:
  // With the GIL held. Installs the handler when on the main thread and Python's SIGINT
  // handler is a Python callable (not SIG_IGN or SIG_DFL); otherwise does nothing.
  explicit SigintCancel(std::atomic<bool>* cancel);
  // Restores the previous handler (when Restore has not).
  ~SigintCancel();
  SigintCancel(const SigintCancel&) = delete;
  SigintCancel& operator=(const SigintCancel&) = delete;

  // Restores the previous handler; then, when a SIGINT arrived meanwhile, hands it to Python:
  // throws pybind11::error_already_set with what its handler raised (KeyboardInterrupt by
  // default), or KeyboardInterrupt when that handler returned. With the GIL held.
  void RestoreAndRaise();

 private:
  void Restore();

  bool installed_ = false;
  struct sigaction previous_ {};
  std::atomic<bool>* previous_cancel_ = nullptr;
};

// f() with the GIL released (f must not touch Python objects except under
// py::gil_scoped_acquire).
template <class F>
auto WithoutGil(F&& f) -> decltype(f()) {
  pybind11::gil_scoped_release release;
  return f();
}

}  // namespace dmoc_python
