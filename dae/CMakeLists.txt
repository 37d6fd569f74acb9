# Every .cc in this folder belongs to the library: a new joint type is one new file.
file(GLOB DAE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(dmoc_dae STATIC ${DAE_SOURCES})
dmoc_precompile_headers(dmoc_dae)
target_link_libraries(dmoc_dae PUBLIC dmoc_common Eigen3::Eigen ${DMOC_SUNDIALS_LIBS})
target_include_directories(dmoc_dae PUBLIC ${PROJECT_SOURCE_DIR})
