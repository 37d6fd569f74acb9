#include "python/errors.h"

#include <cstdlib>
#include <stdexcept>

namespace py = pybind11;

namespace dmoc_python {
namespace {

// Owned by the module (module attributes); created once at import.
PyObject* g_error = nullptr;
PyObject* g_input_error = nullptr;
PyObject* g_numerical_error = nullptr;

PyObject* NewException(py::module_& m, const char* name, const char* doc, PyObject* bases) {
  const std::string qualified = std::string("dmoc.") + name;
  PyObject* type = PyErr_NewExceptionWithDoc(qualified.c_str(), doc, bases, nullptr);
  if (!type) throw py::error_already_set();
  m.add_object(name, py::reinterpret_borrow<py::object>(type));
  return type;
}

[[noreturn]] void Raise(PyObject* type, const py::object& instance) {
  PyErr_SetObject(type, instance.ptr());
  throw py::error_already_set();
}

}  // namespace

void DefineErrors(py::module_& m) {
  g_error = NewException(m, "Error", "Base class of dmoc's errors.", PyExc_Exception);
  py::tuple input_bases = py::make_tuple(py::handle(g_error), py::handle(PyExc_ValueError));
  g_input_error = NewException(
      m, "InputError",
      "Invalid input (the command line's exit code 2): the file, an override, an argument.\n\n"
      "Attributes: file (the file, or None), field (the path in it, e.g. 'bodies.rod.mass' or\n"
      "'--set parameters.mm=5', or the culprit), problem (what is wrong).",
      input_bases.ptr());
  py::tuple numerical_bases = py::make_tuple(py::handle(g_error), py::handle(PyExc_RuntimeError));
  g_numerical_error = NewException(
      m, "NumericalError",
      "A numerical failure (the command line's exit code 1): an integration or the optimiser\n"
      "failed, a check failed, or (require_convergence=True) the optimiser did not converge.\n\n"
      "Attributes: stop_reason (the optimiser's, or None), result (the Result of an\n"
      "unconverged solve, else None).",
      numerical_bases.ptr());
}

void RaiseInputError(const common::InputError& e, const std::string& file) {
  const std::string& where = e.where();
  py::object file_attr = py::none();
  std::string field = where;
  if (!file.empty() && where.compare(0, file.size(), file) == 0) {
    if (where.size() == file.size()) {
      file_attr = py::str(file);
      field.clear();
    } else if (where.compare(file.size(), 2, ": ") == 0) {
      file_attr = py::str(file);
      field = where.substr(file.size() + 2);
    }
  }
  py::object instance = py::reinterpret_borrow<py::object>(g_input_error)(e.what());
  instance.attr("file") = file_attr;
  instance.attr("field") = field.empty() ? py::object(py::none()) : py::object(py::str(field));
  instance.attr("problem") = py::str(e.problem());
  Raise(g_input_error, instance);
}

void RaiseNumericalError(const std::string& message, const std::string& stop_reason,
                         py::object result) {
  py::object instance = py::reinterpret_borrow<py::object>(g_numerical_error)(message);
  instance.attr("stop_reason") =
      stop_reason.empty() ? py::object(py::none()) : py::object(py::str(stop_reason));
  instance.attr("result") = result;
  Raise(g_numerical_error, instance);
}

std::string StripErrorPrefix(const std::string& text) {
  std::string s = text;
  const std::string prefix = "error: ";
  if (s.compare(0, prefix.size(), prefix) == 0) s = s.substr(prefix.size());
  while (!s.empty() && s.back() == '\n') s.pop_back();
  return s;
}

MemoryStream::MemoryStream() : file_(open_memstream(&buffer_, &size_)) {
  if (!file_) throw std::runtime_error("open_memstream failed");
}

MemoryStream::~MemoryStream() {
  std::fclose(file_);
  std::free(buffer_);
}

std::string MemoryStream::str() {
  std::fflush(file_);
  return std::string(buffer_, size_);
}

}  // namespace dmoc_python
