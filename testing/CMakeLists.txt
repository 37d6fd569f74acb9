# The catalogue built in code: fixtures for the tests and the benchmarks, not part of the product
# libraries (the shipped problem files under problems/ say the same in YAML).
file(GLOB TESTING_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(dmoc_testing STATIC ${TESTING_SOURCES})
dmoc_precompile_headers(dmoc_testing)
target_link_libraries(dmoc_testing PUBLIC dmoc_ocp)
