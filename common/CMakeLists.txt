# What every layer uses: the one input-error type and the wall-clock deadline. Header-only.
add_library(dmoc_common INTERFACE)
target_include_directories(dmoc_common INTERFACE ${PROJECT_SOURCE_DIR})
