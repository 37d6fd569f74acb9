# The fuzz entry points (fuzz_entries.h) and their regression replay, in every build; with
# -DDMOC_FUZZ=ON (clang only: see the top-level CMakeLists) also one libFuzzer executable per
# entry point, run by scripts/fuzz.
add_library(dmoc_fuzz_entries STATIC fuzz_entries.cc)
target_link_libraries(dmoc_fuzz_entries PUBLIC dmoc_app)

dmoc_add_test(fuzz_regressions_test SOURCES regressions_test.cc LIBS dmoc_fuzz_entries)
target_compile_definitions(fuzz_regressions_test PRIVATE DMOC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

if(DMOC_FUZZ)
  foreach(target problem_file expression batch_manifest controls_csv)
    add_executable(fuzz_${target} ${target}_fuzzer.cc)
    target_link_libraries(fuzz_${target} PRIVATE dmoc_fuzz_entries)
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
    list(APPEND _fuzzers fuzz_${target})
  endforeach()
  add_custom_target(fuzzers DEPENDS ${_fuzzers})
endif()
