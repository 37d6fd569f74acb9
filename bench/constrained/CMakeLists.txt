# constrained_timing: the constrained control problems (PD-2c, PD-2d, MP-3c, MP-3d, those whose
# files exist) per optimiser beside the collocation reference, in one run (bench/README.md). Not
# a test.
if(NOT (TARGET dmoc_app AND TARGET dmoc_problems))
  return()
endif()
add_executable(constrained_timing constrained_timing.cc)
target_link_libraries(constrained_timing PRIVATE dmoc_app dmoc_problems)
target_compile_definitions(constrained_timing PRIVATE DMOC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# path_aggregate: MP-3c's path constraint per point against KS aggregates (bench/README.md).
add_executable(path_aggregate path_aggregate.cc)
target_link_libraries(path_aggregate PRIVATE dmoc_app dmoc_problems)
target_compile_definitions(path_aggregate PRIVATE DMOC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
