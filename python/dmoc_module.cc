// The Python module dmoc._dmoc (docs/python.md): problem files loaded, checked, solved,
// simulated and referenced by the command line's own library code (apps/), results as numpy
// arrays and dicts. The package dmoc (python/dmoc/__init__.py) re-exports it with load() and
// batch() on top.
#include <pybind11/eigen.h>
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <atomic>
#include <thread>

#include "apps/commands.h"
#include "apps/design_file.h"
#include "apps/outputs.h"
#include "apps/plot.h"
#include "apps/reference_core.h"
#include "apps/simulate_core.h"
#include "apps/solve_core.h"
#include "common/input_error.h"
#include "ocp/thread_budget.h"
#include "python/design.h"
#include "python/errors.h"
#include "python/interruptible.h"
#include "python/result.h"

namespace py = pybind11;

namespace dmoc_python {
namespace {

struct Problem {
  std::shared_ptr<const apps::LoadedProblem> loaded;
  const std::string& file() const { return loaded->spec.file; }
};

// A Problem, or a DesignProblem for a design file (as the commands tell them apart).
py::object Load(const std::string& file, const std::vector<std::string>& overrides) {
  const bool design_file = Guarded(file, [&]() { return apps::IsDesignFile(file); });
  if (design_file) return LoadDesign(file, overrides);
  return Guarded(file, [&]() {
    return py::cast(
        Problem{std::make_shared<const apps::LoadedProblem>(apps::LoadProblem(file, overrides))});
  });
}

std::string Check(const Problem& self, bool gradient) {
  return Guarded(self.file(), [&]() {
    MemoryStream out, err;
    const int status = WithoutGil(
        [&]() { return apps::CheckLoaded(*self.loaded, gradient, out.file(), err.file()); });
    if (status != apps::kExitOk) RaiseNumericalError(StripErrorPrefix(err.str()), "", py::none());
    return out.str();
  });
}

// The coefficients a control argument names: a Result (its controls), a solve's summary.json,
// or an array of coefficients. None: empty (the file's initial guess).
Eigen::VectorXd CoefficientsOf(const Problem& self, const py::object& controls,
                               const char* argument) {
  const apps::LoadedProblem& p = *self.loaded;
  if (controls.is_none()) return Eigen::VectorXd();
  Eigen::VectorXd c;
  if (py::isinstance<Result>(controls)) {
    c = controls.cast<const Result&>().info.coefficients;
  } else if (py::isinstance<py::str>(controls)) {
    return apps::CoefficientsFromSummary(p, controls.cast<std::string>());
  } else {
    c = controls.cast<Eigen::VectorXd>();
  }
  const Eigen::Index n = p.problem.InitialCoefficients().size();
  if (c.size() != n) {
    throw common::InputError(p.spec.file, std::string(argument) + ": " +
                                              std::to_string(c.size()) +
                                              " control coefficients, the problem has " +
                                              std::to_string(n));
  }
  return c;
}

int ThreadsOrCores(const std::optional<int>& threads) {
  if (!threads) return std::max(1u, std::thread::hardware_concurrency());
  if (*threads < 1) {
    throw common::InputError("threads", "must be at least 1, got " + std::to_string(*threads));
  }
  return *threads;
}

Result Solve(const Problem& self, std::optional<int> threads, const py::object& init,
             const py::object& callback, bool verbose, bool require_convergence) {
  return Guarded(self.file(), [&]() {
    const Eigen::VectorXd initial = CoefficientsOf(self, init, "init");
    const int budget_threads = ThreadsOrCores(threads);
    std::atomic<bool> cancel{false};
    std::exception_ptr callback_error;
    apps::SolveHooks hooks;
    hooks.cancel = &cancel;
    if (!callback.is_none()) {
      hooks.on_iteration = [&](const ocp::IterationRecord& r) {
        if (callback_error) return;
        py::gil_scoped_acquire acquire;
        try {
          callback(RecordDict(r));
        } catch (...) {  // stops the solve; raised once it has stopped
          callback_error = std::current_exception();
          cancel = true;
        }
      };
    }
    SigintCancel sigint(&cancel);
    apps::SolveOutcome out = WithoutGil([&]() {
      ocp::ThreadBudget budget(budget_threads);
      const ocp::ThreadBudget::Lease own(&budget);
      return apps::SolveLoaded(*self.loaded, verbose, &budget, initial, hooks);
    });
    if (callback_error) std::rethrow_exception(callback_error);
    sigint.RestoreAndRaise();
    if (out.interrupted) {
      PyErr_SetString(PyExc_KeyboardInterrupt, out.error.c_str());
      throw py::error_already_set();
    }
    if (!out.ok) RaiseNumericalError(self.file() + ": " + out.error, out.info.stop_reason, py::none());
    Result r{self.loaded, std::move(out.simulation), std::move(out.info), std::move(out.history)};
    if (require_convergence && !r.info.converged) {
      RaiseNumericalError(self.file() + ": the optimiser did not converge (" +
                              r.info.stop_reason + "): " + r.info.message,
                          r.info.stop_reason, py::cast(r));
    }
    return r;
  });
}

Result Simulate(const Problem& self, const py::object& controls) {
  return Guarded(self.file(), [&]() {
    const apps::LoadedProblem& p = *self.loaded;
    std::string source;
    std::unique_ptr<ocp::CostControl> u;
    if (py::isinstance<py::str>(controls)) {  // a CSV or a summary.json, as --controls
      source = controls.cast<std::string>();
      u = apps::ControlsFromPath(p, source);
    } else if (controls.is_none()) {
      u = apps::InitialGuessControl(p);
    } else {
      const Eigen::VectorXd c = CoefficientsOf(self, controls, "controls");
      source = py::isinstance<Result>(controls) ? "a Result" : "the coefficients given";
      u = apps::CoefficientControl(p, c);
    }
    apps::SimulationResult sim = WithoutGil([&]() { return apps::Simulate(p, *u); });
    if (!sim.ok) RaiseNumericalError(p.spec.file + ": integration failed: " + sim.message, "", py::none());
    apps::RunInfo info = apps::SimulationInfo(sim, source);
    if (!controls.is_none() && !py::isinstance<py::str>(controls))
      info.coefficients = CoefficientsOf(self, controls, "controls");
    return Result{self.loaded, std::move(sim), std::move(info), {}};
  });
}

Result Reference(const Problem& self, bool verbose) {
  return Guarded(self.file(), [&]() {
    apps::ReferenceOutcome ref =
        WithoutGil([&]() { return apps::SolveReferenceLoaded(*self.loaded, verbose); });
    if (!ref.ok) {
      RaiseNumericalError(self.file() + ": the reference solve did not converge: " + ref.error,
                          "", py::none());
    }
    return Result{self.loaded, std::move(ref.simulation), std::move(ref.info), {}};
  });
}

int Batch(const std::string& manifest, int jobs, const std::string& out, const std::string& shard,
          bool verbose) {
  return Guarded(manifest, [&]() {
    if (jobs < 1) throw common::InputError("jobs", "must be at least 1, got " + std::to_string(jobs));
    apps::BatchOptions options;
    options.manifest = manifest;
    options.jobs = jobs;
    options.out = out;
    options.quiet = !verbose;
    options.shard = shard;
    py::gil_scoped_release release;  // not interruptible: a batch is resumed by running it again
    return apps::RunBatch(options);
  });
}

void DefineProblem(py::module_& m) {
  py::class_<Problem>(m, "Problem", R"(A problem file loaded, overridden and validated (dmoc.load).

Immutable: every method runs on the file as loaded, so one Problem may be solved from several
threads at once.)")
      .def_property_readonly("name", [](const Problem& p) { return p.loaded->spec.name; },
                             "The problem's name (its file's `name`).")
      .def_property_readonly("description",
                             [](const Problem& p) { return p.loaded->spec.description; },
                             "The file's description.")
      .def_property_readonly("file", &Problem::file, "The path it was loaded from.")
      .def_property_readonly("overrides", [](const Problem& p) { return p.loaded->overrides; },
                             "The --set assignments applied, as PATH=VALUE strings.")
      .def_property_readonly("columns", [](const Problem& p) {
            return apps::TrajectoryColumns(*p.loaded->model); },
                             "The columns of trajectory.csv: t, inputs, coordinates, velocities, "
                             "multipliers.")
      .def_property_readonly("initial_coefficients",
                             [](const Problem& p) { return p.loaded->problem.InitialCoefficients(); },
                             "The control coefficients of the file's initial guess.")
      .def("check", &Check, py::arg("gradient") = false, R"(What `dmoc check FILE` does.

Returns the report (bodies, constraints, degrees of freedom, consistency, the derivative check;
with gradient=True the adjoint gradient against central differences and the Taylor test).
Raises NumericalError when a check fails, with the command line's error line.)")
      .def("solve", &Solve, py::kw_only(), py::arg("threads") = py::none(),
           py::arg("init") = py::none(), py::arg("callback") = py::none(),
           py::arg("verbose") = false, py::arg("require_convergence") = false,
           R"(What `dmoc solve FILE` does, without writing files; returns a Result.

threads: as --threads (default: the machine's cores); the result does not depend on it.
init: start from a Result, a solve's summary.json path or an array of coefficients (--init).
callback: called after every iteration with a dict of the iteration record (keys of
  Result.history); an exception it raises stops the solve and is re-raised.
verbose: print the iteration log to stdout as the command line does.
require_convergence: raise NumericalError (with .result) when the optimiser did not converge;
  otherwise such a Result is returned with converged False (the command line's exit 1).
Releases the GIL while it runs. In the main thread, Ctrl-C (SIGINT) stops it before its next
evaluation and raises KeyboardInterrupt (what Python's SIGINT handler raises). Raises InputError for invalid input, NumericalError when no usable solution
was found (an integration or the optimiser failed).)")
      .def("simulate", &Simulate, py::arg("controls") = py::none(),
           R"(What `dmoc simulate FILE` does; returns a Result (stop_reason SIMULATION).

controls: None (the file's initial guess), a Result (its exact control), an array of control
coefficients, or a path: a solve's summary.json (exact) or a CSV with columns t and one per
input (linear in t), as --controls. Raises NumericalError when the integration fails.)")
      .def("reference", &Reference, py::kw_only(), py::arg("verbose") = false,
           R"(What `dmoc reference FILE` does: the independent minimal-coordinate reference.

Returns a Result (controls None). Raises InputError when the file has no reference model or one
it cannot represent, NumericalError when the reference solve does not converge.)")
      .def("__repr__", [](const Problem& p) {
        return "<dmoc.Problem " + p.loaded->spec.name + " from " + p.file() + ">";
      });
}

}  // namespace
}  // namespace dmoc_python

PYBIND11_MODULE(_dmoc, m) {
  using namespace dmoc_python;
  m.doc() = "dmoc's C++ core; use the package dmoc (docs/python.md).";
  DefineErrors(m);
  DefineResult(m);
  DefineProblem(m);
  DefineDesign(m);
  m.def("_load", &Load, py::arg("file"), py::arg("overrides"),
        "Reads FILE with the --set assignments OVERRIDES (PATH=VALUE strings): a Problem, or a "
        "DesignProblem for a design file; see dmoc.load.");
  m.def("_batch", &Batch, py::arg("manifest"), py::arg("jobs"), py::arg("out"), py::arg("shard"),
        py::arg("verbose"),
        "dmoc batch MANIFEST --jobs JOBS --out OUT [--shard SHARD]; the exit code.");
}
