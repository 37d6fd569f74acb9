// libFuzzer target: fuzz::ProblemFileInput (tests/fuzz/fuzz_entries.h). Built with -DDMOC_FUZZ=ON;
// run by scripts/fuzz.
#include <cstddef>
#include <cstdint>

#include "tests/fuzz/fuzz_entries.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  fuzz::InitializeFuzzing();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  fuzz::RunOne(&fuzz::ProblemFileInput, data, size);
  return 0;
}
