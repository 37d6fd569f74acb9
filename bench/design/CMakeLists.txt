# design_timing: one design iteration of DS-1 and DS-5 (analyses, all sensitivities) from the
# files and from the code-built problems, the minimisers' totals and the independent reference's
# NLP solve in the same run (bench/design/README in design_timing.cc's header). Not a test.
if(NOT (TARGET dmoc_app AND TARGET dmoc_design AND TARGET dmoc_problems))
  return()
endif()
add_executable(design_timing design_timing.cc)
target_link_libraries(design_timing PRIVATE dmoc_app dmoc_design dmoc_problems nlohmann_json::nlohmann_json)
target_compile_definitions(design_timing PRIVATE DMOC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
