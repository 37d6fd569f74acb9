# Minimal-coordinate models and the reference (Pontryagin BVP) solver. They share no code with
# the descriptor path (dae/, ocp/): only problem data.
file(GLOB PROBLEMS_SOURCES CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/minimal/*.cc ${CMAKE_CURRENT_SOURCE_DIR}/reference/*.cc)
# The collocation reference (problems/reference/collocation_*, radau_*) needs IPOPT: its own
# library, left out without IPOPT (its tests are then skipped). Its committed values
# (constrained_references.*) stay in dmoc_problems, usable without IPOPT.
set(PROBLEMS_COLLOCATION_SOURCES ${PROBLEMS_SOURCES})
list(FILTER PROBLEMS_COLLOCATION_SOURCES INCLUDE REGEX "/reference/collocation_[^/]*\\.cc$")
list(FILTER PROBLEMS_SOURCES EXCLUDE REGEX "/reference/collocation_[^/]*\\.cc$")
if(PROBLEMS_SOURCES)
  add_library(dmoc_problems STATIC ${PROBLEMS_SOURCES})
  dmoc_precompile_headers(dmoc_problems)
  target_link_libraries(dmoc_problems PUBLIC Eigen3::Eigen SUNDIALS::cvodes_shared
                        SUNDIALS::nvecserial_shared SUNDIALS::sunmatrixdense_shared
                        SUNDIALS::sunlinsoldense_shared)
  target_include_directories(dmoc_problems PUBLIC ${PROJECT_SOURCE_DIR})
endif()

pkg_check_modules(IPOPT QUIET IMPORTED_TARGET ipopt)
if(IPOPT_FOUND AND PROBLEMS_COLLOCATION_SOURCES AND TARGET dmoc_problems)
  add_library(dmoc_problems_collocation STATIC ${PROBLEMS_COLLOCATION_SOURCES})
  dmoc_precompile_headers(dmoc_problems_collocation)
  target_link_libraries(dmoc_problems_collocation PUBLIC dmoc_problems PkgConfig::IPOPT)
else()
  message(STATUS "problems: IPOPT not found, the collocation reference is left out")
endif()
