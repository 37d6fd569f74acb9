// The module's exceptions (docs/python.md §4): the command line's error contract in Python.
//   dmoc.Error                      base of both
//   dmoc.InputError(Error, ValueError)       exit code 2: .file, .field, .problem
//   dmoc.NumericalError(Error, RuntimeError) exit code 1: .stop_reason, .result
// str(e) is the command line's error line without "error: ".
#pragma once

#include <pybind11/pybind11.h>

#include <cstdio>
#include <string>

#include "common/input_error.h"

namespace dmoc_python {

void DefineErrors(pybind11::module_& m);

// Raises dmoc.InputError for e, whose where() names `file` and the field in it ("FILE: PATH"),
// or another culprit (then .file is None and .field that culprit).
[[noreturn]] void RaiseInputError(const common::InputError& e, const std::string& file);

// Raises dmoc.NumericalError(message) with .stop_reason (None when empty) and .result.
[[noreturn]] void RaiseNumericalError(const std::string& message, const std::string& stop_reason,
                                      pybind11::object result);

// f(), with a common::InputError it throws raised as dmoc.InputError about `file`.
template <class F>
auto Guarded(const std::string& file, F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const common::InputError& e) {
    RaiseInputError(e, file);
  }
}

// "error: X\n..." -> "X..." (the first line of a command's error output, as a message).
std::string StripErrorPrefix(const std::string& text);

// A FILE* writing into memory (open_memstream), for the commands that print a report.
class MemoryStream {
 public:
  MemoryStream();
  ~MemoryStream();
  MemoryStream(const MemoryStream&) = delete;
  MemoryStream& operator=(const MemoryStream&) = delete;
  std::FILE* file() { return file_; }
  std::string str();  // what has been written so far

 private:
  char* buffer_ = nullptr;
  size_t size_ = 0;
  std::FILE* file_ = nullptr;
};

}  // namespace dmoc_python
