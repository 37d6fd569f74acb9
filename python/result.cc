#include "python/result.h"

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <fmt/format.h>

#include "apps/outputs.h"
#include "apps/plot.h"
#include "python/errors.h"

namespace py = pybind11;

namespace dmoc_python {
namespace {

// The fields of ocp::IterationRecord, by the names the dicts use.
template <class F>
void ForEachRecordField(F&& f) {
  f("iteration", [](const ocp::IterationRecord& r) { return double(r.iteration); }, true);
  f("cost", [](const ocp::IterationRecord& r) { return r.cost; }, false);
  f("cost_change", [](const ocp::IterationRecord& r) { return r.cost_change; }, false);
  f("gradient_norm", [](const ocp::IterationRecord& r) { return r.gradient_norm; }, false);
  f("relative_gradient_norm",
    [](const ocp::IterationRecord& r) { return r.relative_gradient_norm; }, false);
  f("step_norm", [](const ocp::IterationRecord& r) { return r.step_norm; }, false);
  f("step_size", [](const ocp::IterationRecord& r) { return r.step_size; }, false);
  f("evaluations", [](const ocp::IterationRecord& r) { return double(r.evaluations); }, true);
  f("inner_iterations", [](const ocp::IterationRecord& r) { return double(r.inner_iterations); },
    true);
  f("forward_solves", [](const ocp::IterationRecord& r) { return double(r.forward_solves); },
    true);
  f("backward_solves", [](const ocp::IterationRecord& r) { return double(r.backward_solves); },
    true);
  f("iteration_time_seconds",
    [](const ocp::IterationRecord& r) { return r.iteration_time_seconds; }, false);
  f("cumulative_time_seconds",
    [](const ocp::IterationRecord& r) { return r.cumulative_time_seconds; }, false);
}

py::dict History(const Result& r) {
  py::dict d;
  ForEachRecordField([&](const char* name, auto get, bool integer) {
    if (integer) {
      py::array_t<long> a(static_cast<py::ssize_t>(r.history.size()));
      for (size_t k = 0; k < r.history.size(); ++k) a.mutable_at(k) = long(get(r.history[k]));
      d[name] = a;
    } else {
      py::array_t<double> a(static_cast<py::ssize_t>(r.history.size()));
      for (size_t k = 0; k < r.history.size(); ++k) a.mutable_at(k) = get(r.history[k]);
      d[name] = a;
    }
  });
  return d;
}

// trajectory.csv as columns: the same samples TrajectoryCsv writes, in its column order.
py::dict Trajectory(const Result& r) {
  const dae::Trajectory& tr = r.simulation.trajectory;
  const std::vector<std::string> columns = apps::TrajectoryColumns(*r.loaded->model);
  const py::ssize_t nt = static_cast<py::ssize_t>(tr.t.size());
  py::dict d;
  d[py::str(columns[0])] = py::array_t<double>(nt, tr.t.data());
  size_t column = 1;
  for (const Eigen::MatrixXd* m : {&tr.u, &tr.q, &tr.v, &tr.lambda}) {
    for (Eigen::Index row = 0; row < m->rows(); ++row) {
      py::array_t<double> a(nt);
      for (py::ssize_t k = 0; k < nt; ++k) a.mutable_at(k) = (*m)(row, k);
      d[py::str(columns[column++])] = a;
    }
  }
  return d;
}

py::object Summary(const Result& r) {
  const std::string text = apps::MakeSummary(*r.loaded, r.simulation, r.info).dump();
  return py::module_::import("json").attr("loads")(text);
}

py::list Write(const Result& r, const std::string& dir, bool plot, const std::string& format) {
  return Guarded(dir, [&]() {
    const apps::FigureOptions figures = apps::MakeFigureOptions(plot, format, {}, *r.loaded->model);
    apps::PrepareOutputDirectory(dir);
    py::list files;
    for (const std::string& f : apps::WriteRunOutputs(dir, *r.loaded, r.simulation, r.info, figures))
      files.append(f);
    return files;
  });
}

}  // namespace

py::dict RecordDict(const ocp::IterationRecord& r) {
  py::dict d;
  ForEachRecordField([&](const char* name, auto get, bool integer) {
    if (integer) {
      d[name] = long(get(r));
    } else {
      d[name] = get(r);
    }
  });
  return d;
}

void DefineResult(py::module_& m) {
  py::class_<Result>(m, "Result", R"(One run's results, as `dmoc solve|simulate|reference` would
write them: summary.json as .summary, trajectory.csv as .trajectory, the control's coefficients
as .controls, a solve's iteration log as .history. write(dir) writes those files.)")
      .def_property_readonly("command", [](const Result& r) { return r.info.command; },
                             "'solve', 'simulate' or 'reference'.")
      .def_property_readonly("J", [](const Result& r) { return r.simulation.cost; },
                             "The cost J = terminal + running (ocp::EvaluateCost), as in summary.json.")
      .def_property_readonly("J_running", [](const Result& r) { return r.simulation.running_cost; },
                             "1/2 the integral of the running terms.")
      .def_property_readonly("J_terminal", [](const Result& r) { return r.simulation.terminal_cost; },
                             "The terminal terms h(q(tf), v(tf)).")
      .def_property_readonly("converged", [](const Result& r) { return r.info.converged; },
                             "Whether the optimiser converged (True for a simulation).")
      .def_property_readonly("stop_reason", [](const Result& r) { return r.info.stop_reason; },
                             "CONVERGENCE, NO_CONVERGENCE, LINE_SEARCH_FAILURE, TIME_LIMIT, "
                             "NO_PROGRESS, ..., SIMULATION.")
      .def_property_readonly("message", [](const Result& r) { return r.info.message; },
                             "Why the run stopped, with the numbers that decided it.")
      .def_property_readonly("iterations", [](const Result& r) { return r.info.iterations; },
                             "Iterations of the optimiser (Newton iterations of a reference).")
      .def_property_readonly("wall_seconds", [](const Result& r) { return r.info.wall_seconds; },
                             "Wall time of the run in C++.")
      .def_property_readonly("max_constraint_violation",
                             [](const Result& r) { return r.simulation.max_constraint_violation; },
                             "Largest |Phi| and |Phi_q v| over the output grid.")
      .def_property_readonly("columns",
                             [](const Result& r) { return apps::TrajectoryColumns(*r.loaded->model); },
                             "The keys of .trajectory, in trajectory.csv's order.")
      .def_property_readonly("trajectory", &Trajectory,
                             "dict column name -> numpy array: trajectory.csv's columns "
                             "(t, inputs, coordinates, velocities, multipliers), the same values.")
      .def_property_readonly("history", &History,
                             "dict field -> numpy array over the iterations (iteration 0 = the "
                             "initial point): cost, gradient_norm, relative_gradient_norm, ...; "
                             "empty arrays for a simulation or reference.")
      .def_property_readonly("summary", &Summary,
                             "The dict summary.json holds (json.load of the file dmoc writes).")
      .def_property_readonly("controls",
                             [](const Result& r) -> py::object {
                               if (!r.info.coefficients.size()) return py::none();
                               return py::cast(r.info.coefficients);
                             },
                             "The control's coefficients (numpy array; summary.json's "
                             "control.coefficients), None for a reference.")
      .def("write", &Write, py::arg("dir"), py::kw_only(), py::arg("plot") = false,
           py::arg("format") = "",
           "Writes trajectory.csv, summary.json and with plot=True the figures (format png, "
           "pdf or svg) into dir, as the command line does; returns the files written.")
      .def("__repr__", [](const Result& r) {
        return fmt::format("<dmoc.Result {} {}: J = {:.10g}, {}>", r.info.command,
                           r.loaded->spec.name, r.simulation.cost, r.info.stop_reason);
      });
}

}  // namespace dmoc_python
