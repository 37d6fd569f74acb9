# The constrained optimiser layer shared by mechanism design (design/) and constrained optimal
# control (ocp/): a ConstrainedProblem (variables with bounds, a cost, equality and inequality
# constraints with gradients) and its minimisers, gradient projection with an active set and
# IPOPT (when pkg-config finds it). Depends on Eigen, fmt and IPOPT only.
file(GLOB OPTIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
pkg_check_modules(IPOPT QUIET IMPORTED_TARGET ipopt)
if(NOT IPOPT_FOUND)
  message(STATUS "optim: pkg-config ipopt not found, the IPOPT minimiser is left out")
  list(REMOVE_ITEM OPTIM_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/ipopt_minimizer.cc)
endif()
add_library(dmoc_optim STATIC ${OPTIM_SOURCES})
target_link_libraries(dmoc_optim PUBLIC Eigen3::Eigen fmt::fmt)
target_include_directories(dmoc_optim PUBLIC ${PROJECT_SOURCE_DIR})
if(IPOPT_FOUND)
  target_link_libraries(dmoc_optim PUBLIC PkgConfig::IPOPT)
  target_compile_definitions(dmoc_optim PUBLIC DMOC_HAVE_IPOPT=1)
endif()
