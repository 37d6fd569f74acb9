# dmoc_bench: the benchmark harness (bench/README.md). Needs the solver (dmoc_ocp), the
# reference (dmoc_problems) and the problem-file loader (dmoc_app); the IPOPT baseline and the
# dmoc executable (batch section) are used when they exist. Benchmarks compare, they never pass
# or fail: nothing here is registered with ctest.
if(NOT (TARGET dmoc_app AND TARGET dmoc_ocp AND TARGET dmoc_problems))
  message(STATUS "bench/harness: dmoc_app, dmoc_ocp or dmoc_problems missing, dmoc_bench skipped")
  return()
endif()

file(GLOB HARNESS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_executable(dmoc_bench ${HARNESS_SOURCES})
target_link_libraries(dmoc_bench PRIVATE dmoc_app dmoc_testing dmoc_problems nlohmann_json::nlohmann_json
                      CLI11::CLI11)
target_compile_definitions(dmoc_bench PRIVATE
    DMOC_BENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    DMOC_BENCH_COMPILER="${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}"
    DMOC_BENCH_BUILD_TYPE="${CMAKE_BUILD_TYPE}")
if(TARGET dmoc)
  target_compile_definitions(dmoc_bench PRIVATE DMOC_BENCH_DMOC_PATH="$<TARGET_FILE:dmoc>")
endif()
# bench/baselines is configured before this folder (alphabetical glob in bench/CMakeLists.txt).
if(TARGET dmoc_baseline_collocation)
  target_link_libraries(dmoc_bench PRIVATE dmoc_baseline_collocation)
  target_compile_definitions(dmoc_bench PRIVATE DMOC_BENCH_HAVE_BASELINE=1)
endif()
if(TARGET dmoc_baseline_radau)
  target_link_libraries(dmoc_bench PRIVATE dmoc_baseline_radau)
  target_compile_definitions(dmoc_bench PRIVATE DMOC_BENCH_HAVE_RADAU=1)
endif()
