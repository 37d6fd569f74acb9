# The direct-collocation + IPOPT baselines (minimal coordinates) that dmoc's times are compared
# with. Hermite-Simpson: independent of dae/, ocp/ and problems/ by design; Radau (below): the
# collocation reference of problems/reference, still nothing of dae/ or ocp/. Skipped, not
# failed, without IPOPT (Debian: coinor-libipopt-dev).
pkg_check_modules(IPOPT QUIET IMPORTED_TARGET ipopt)
if(NOT IPOPT_FOUND)
  message(STATUS "bench/baselines: pkg-config ipopt not found, collocation baseline skipped")
  return()
endif()

add_library(dmoc_baseline_collocation STATIC collocation.cc self_check.cc)
target_include_directories(dmoc_baseline_collocation PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(dmoc_baseline_collocation PUBLIC PkgConfig::IPOPT)

add_executable(collocation_baseline collocation_baseline.cc)
target_link_libraries(collocation_baseline PRIVATE dmoc_baseline_collocation CLI11::CLI11)

# The baseline's own derivative and physics check runs with the test suite (fast).
add_test(NAME baseline_collocation_self_check COMMAND collocation_baseline --self-check)

# The Radau baseline (control at the collocation points, radau_baseline.h) is the collocation
# reference of problems/reference at bench settings; built when that library is.
if(TARGET dmoc_problems_collocation)
  add_library(dmoc_baseline_radau STATIC radau_baseline.cc)
  target_include_directories(dmoc_baseline_radau PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(dmoc_baseline_radau PUBLIC dmoc_problems_collocation)
endif()
