// The entry points the fuzz targets drive (tests/fuzz/*_fuzzer.cc) and the regression test
// replays (tests/fuzz/regressions_test.cc): each feeds one input through the same functions the
// dmoc command line uses. The contract under test: an input is either accepted or rejected with
// common::InputError (apps::ExpressionError for the bare expression parser); any other
// exception, a crash, a sanitizer report, a hang or an unbounded allocation is a bug.
#pragma once

#include <cstddef>
#include <string>

namespace fuzz {

// A problem file: the text as YAML, with every line that starts with "#set " (a YAML comment,
// so the shipped problem files are valid seeds) taken as one --set override, in order. Loads it
// as `dmoc check` does (apps::LoadProblem: read, override, parse, build the model and problem).
void ProblemFileInput(const std::string& data);

// An expression of a problem file, in a scope of a few parameters (m, l, theta0) and t.
void ExpressionInput(const std::string& data);

// A batch manifest (either form: the reader tells YAML from one job per line).
void BatchManifestInput(const std::string& data);

// A `simulate --controls` CSV for a pendulum with one input u on [0, 1]; the control read is
// evaluated on every piece.
void ControlsCsvInput(const std::string& data);

// For the fuzz executables, before the first input: a memory limit for problem files of 0.25 GiB
// (DMOC_MEMORY_LIMIT_GB, unless set) instead of 8, so that a grid the reader accepts allocates
// far less than libFuzzer's limit and loads in milliseconds.
void InitializeFuzzing();

// Calls `entry` on the bytes, swallowing only the rejections the contract allows.
void RunOne(void (*entry)(const std::string&), const unsigned char* data, size_t size);

}  // namespace fuzz
