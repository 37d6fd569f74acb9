#include "python/interruptible.h"

namespace py = pybind11;

namespace dmoc_python {
namespace {

// The flag of the innermost installed SigintCancel (a callback may solve again, nested) and
// whether a SIGINT arrived: all the handler touches.
std::atomic<std::atomic<bool>*> g_cancel{nullptr};
volatile sig_atomic_t g_interrupted = 0;

extern "C" void OnSigint(int) {
  g_interrupted = 1;
  if (std::atomic<bool>* cancel = g_cancel.load()) cancel->store(true);
}

bool PythonHandlesSigint() {
  py::module_ threading = py::module_::import("threading");
  if (!threading.attr("current_thread")().is(threading.attr("main_thread")())) return false;
  py::module_ signal_module = py::module_::import("signal");
  const py::object handler = signal_module.attr("getsignal")(signal_module.attr("SIGINT"));
  return PyCallable_Check(handler.ptr()) != 0;  // not SIG_IGN, SIG_DFL or None (set from C)
}

}  // namespace

SigintCancel::SigintCancel(std::atomic<bool>* cancel) {
  if (!PythonHandlesSigint()) return;
  struct sigaction action {};
  action.sa_handler = &OnSigint;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_ONSTACK;
  previous_cancel_ = g_cancel.exchange(cancel);
  g_interrupted = 0;
  if (sigaction(SIGINT, &action, &previous_) != 0) {
    g_cancel.store(previous_cancel_);
    return;
  }
  installed_ = true;
}

SigintCancel::~SigintCancel() { Restore(); }

void SigintCancel::Restore() {
  if (!installed_) return;
  sigaction(SIGINT, &previous_, nullptr);
  g_cancel.store(previous_cancel_);
  installed_ = false;
}

void SigintCancel::RestoreAndRaise() {
  const bool was_installed = installed_;
  Restore();
  if (!was_installed || !g_interrupted) return;
  g_interrupted = 0;
  raise(SIGINT);  // now Python's handler: it notes the signal for PyErr_CheckSignals
  if (PyErr_CheckSignals() != 0) throw py::error_already_set();
  PyErr_SetString(PyExc_KeyboardInterrupt, "interrupted");
  throw py::error_already_set();
}

}  // namespace dmoc_python
