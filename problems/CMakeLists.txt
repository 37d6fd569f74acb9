# Minimal-coordinate models and the reference (Pontryagin BVP) solver. They share no code with
# the descriptor path (dae/, ocp/): only problem data.
file(GLOB PROBLEMS_SOURCES CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/minimal/*.cc ${CMAKE_CURRENT_SOURCE_DIR}/reference/*.cc)
if(PROBLEMS_SOURCES)
  add_library(dmoc_problems STATIC ${PROBLEMS_SOURCES})
  target_link_libraries(dmoc_problems PUBLIC Eigen3::Eigen SUNDIALS::cvodes_shared
                        SUNDIALS::nvecserial_shared SUNDIALS::sunmatrixdense_shared
                        SUNDIALS::sunlinsoldense_shared)
  target_include_directories(dmoc_problems PUBLIC ${PROJECT_SOURCE_DIR})
endif()
