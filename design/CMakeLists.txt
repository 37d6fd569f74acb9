# The mechanism design layer (Sohoni-Haug): driven-mechanism analyses on an input grid, design
# functionals with adjoint sensitivities, and constrained optimisers (gradient projection with an
# active set; IPOPT when pkg-config finds it).
file(GLOB DESIGN_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
pkg_check_modules(IPOPT QUIET IMPORTED_TARGET ipopt)
if(NOT IPOPT_FOUND)
  message(STATUS "design: pkg-config ipopt not found, the IPOPT minimiser is left out")
  list(REMOVE_ITEM DESIGN_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/ipopt_minimizer.cc)
endif()
add_library(dmoc_design STATIC ${DESIGN_SOURCES})
target_link_libraries(dmoc_design PUBLIC dmoc_dae fmt::fmt)
target_include_directories(dmoc_design PUBLIC ${PROJECT_SOURCE_DIR})
if(IPOPT_FOUND)
  target_link_libraries(dmoc_design PUBLIC PkgConfig::IPOPT)
  target_compile_definitions(dmoc_design PUBLIC DMOC_HAVE_IPOPT=1)
endif()
