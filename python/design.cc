#include "python/design.h"

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <memory>
#include <sstream>

#include "apps/commands.h"
#include "apps/design_core.h"
#include "apps/design_file.h"
#include "python/errors.h"
#include "python/interruptible.h"

namespace py = pybind11;

namespace dmoc_python {
namespace {

struct DesignProblem {
  std::string file;
  std::vector<std::string> overrides;
  std::shared_ptr<const design::DesignProblem> problem;
  std::shared_ptr<const apps::DesignFileExtras> extras;
};

struct DesignResult {
  DesignProblem source;
  apps::DesignOutcome outcome;
};

py::object JsonToPython(const nlohmann::json& j) {
  return py::module_::import("json").attr("loads")(j.dump());
}

// analyses.csv as columns of doubles (its %.17g text reads back exactly).
py::dict Columns(const std::string& csv) {
  std::istringstream in(csv);
  std::string line, cell;
  std::getline(in, line);
  std::vector<std::string> names;
  for (std::istringstream header(line); std::getline(header, cell, ',');) names.push_back(cell);
  std::vector<std::vector<double>> values(names.size());
  while (std::getline(in, line)) {
    std::istringstream row(line);
    for (size_t k = 0; k < names.size() && std::getline(row, cell, ','); ++k)
      values[k].push_back(std::strtod(cell.c_str(), nullptr));
  }
  py::dict d;
  for (size_t k = 0; k < names.size(); ++k)
    d[py::str(names[k])] = py::array_t<double>(values[k].size(), values[k].data());
  return d;
}

std::string Check(const DesignProblem& self, bool gradient) {
  return Guarded(self.file, [&]() {
    MemoryStream out;
    const int status = WithoutGil(
        [&]() { return apps::DesignCheck(*self.problem, self.file, gradient, out.file()); });
    if (status != apps::kExitOk) {
      RaiseNumericalError(self.file + ": the design gradient check failed:\n" + out.str(), "",
                          py::none());
    }
    return out.str();
  });
}

DesignResult Solve(const DesignProblem& self, const std::string& method, int max_iterations,
                   bool require_convergence) {
  return Guarded(self.file, [&]() {
    apps::DesignOutcome outcome = WithoutGil([&]() {
      return apps::SolveDesign(*self.problem, self.file, method, max_iterations);
    });
    if (!outcome.ok) RaiseNumericalError(self.file + ": " + outcome.error, outcome.error, py::none());
    DesignResult r{self, std::move(outcome)};
    if (require_convergence && !r.outcome.summary.converged) {
      RaiseNumericalError(self.file + ": the optimiser did not converge (" +
                              r.outcome.summary.stop_reason + ")",
                          r.outcome.summary.stop_reason, py::cast(r));
    }
    return r;
  });
}

py::list Write(const DesignResult& r, const std::string& dir, bool plot, const std::string& format) {
  return Guarded(dir, [&]() {
    if (!plot && !format.empty()) throw common::InputError("format", "needs plot=True");
    const apps::ImageFormat f = format.empty() ? apps::ImageFormat::kPng : apps::ParseImageFormat(format);
    py::list files;
    for (const std::string& file : apps::WriteDesignOutputs(dir, *r.source.problem, *r.source.extras,
                                                            r.outcome, plot, f))
      files.append(file);
    return files;
  });
}

py::dict Design(const DesignResult& r) {
  py::dict d;
  const design::DesignProblem& p = *r.source.problem;
  for (int k = 0; k < p.num_variables(); ++k) d[py::str(p.variable_names[k])] = r.outcome.summary.b[k];
  return d;
}

void DefineDesignProblem(py::module_& m) {
  py::class_<DesignProblem>(m, "DesignProblem", R"(A design file loaded (dmoc.load of a file whose
top level is `design:`): a driven mechanism whose data are expressions of design variables, its
cost and constraints (docs/mechanism-design.md).)")
      .def_property_readonly("name", [](const DesignProblem& d) { return d.problem->id; },
                             "The design's name.")
      .def_property_readonly("file", [](const DesignProblem& d) { return d.file; },
                             "The path it was loaded from.")
      .def_property_readonly("overrides", [](const DesignProblem& d) { return d.overrides; },
                             "The --set assignments applied.")
      .def_property_readonly("variables",
                             [](const DesignProblem& d) { return d.problem->variable_names; },
                             "The design variables' names, in the order of the design vector.")
      .def_property_readonly("start", [](const DesignProblem& d) { return d.problem->start; },
                             "The start design (numpy array).")
      .def("check", &Check, py::arg("gradient") = false,
           R"(What `dmoc check` does on a design file: the report (str); with gradient=True every
functional's adjoint gradient against central differences (NumericalError above 1e-5).)")
      .def("solve", &Solve, py::kw_only(), py::arg("method") = "gradient_projection",
           py::arg("max_iterations") = 3000, py::arg("require_convergence") = false,
           R"(What `dmoc design FILE [--method M]` does, without writing files: a DesignResult.

method: 'gradient_projection' (the default) or 'ipopt'. Releases the GIL (not interruptible).
An unconverged design is returned (converged False) unless require_convergence=True, which
raises NumericalError with it as .result; no design at all is a NumericalError.)")
      .def("__repr__", [](const DesignProblem& d) {
        return "<dmoc.DesignProblem " + d.problem->id + " from " + d.file + ">";
      });
}

void DefineDesignResult(py::module_& m) {
  py::class_<DesignResult>(m, "DesignResult", R"(A design solve's results, as `dmoc design` writes
them: summary.json as .summary, analyses.csv as .analyses; write(dir) writes the files.)")
      .def_property_readonly("cost", [](const DesignResult& r) { return r.outcome.summary.cost; },
                             "The cost functional at the final design.")
      .def_property_readonly("converged",
                             [](const DesignResult& r) { return r.outcome.summary.converged; },
                             "Whether the minimiser converged.")
      .def_property_readonly("stop_reason",
                             [](const DesignResult& r) { return r.outcome.summary.stop_reason; },
                             "Why the minimiser stopped.")
      .def_property_readonly("iterations",
                             [](const DesignResult& r) { return r.outcome.summary.iterations; },
                             "The minimiser's iterations.")
      .def_property_readonly("design", &Design, "dict variable -> value of the final design.")
      .def_property_readonly("summary", [](const DesignResult& r) { return JsonToPython(r.outcome.json); },
                             "The dict summary.json holds.")
      .def_property_readonly("analyses", [](const DesignResult& r) { return Columns(r.outcome.analyses_csv); },
                             "dict column -> numpy array: analyses.csv's columns (alpha, "
                             "coordinates, velocities, accelerations, multipliers, points, "
                             "grid-point functionals).")
      .def("write", &Write, py::arg("dir"), py::kw_only(), py::arg("plot") = false,
           py::arg("format") = "",
           "Writes summary.json, analyses.csv and with plot=True the design figures into dir, "
           "as `dmoc design` does; returns the files written.");
}

}  // namespace

py::object LoadDesign(const std::string& file, const std::vector<std::string>& overrides) {
  return Guarded(file, [&]() {
    auto extras = std::make_shared<apps::DesignFileExtras>();
    auto problem = std::make_shared<const design::DesignProblem>(
        apps::ReadDesignFile(file, overrides, extras.get()));
    return py::cast(DesignProblem{file, overrides, problem, extras});
  });
}

void DefineDesign(py::module_& m) {
  DefineDesignProblem(m);
  DefineDesignResult(m);
}

}  // namespace dmoc_python
