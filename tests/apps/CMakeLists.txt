# Tests that take more than a few seconds carry the ctest label "slow" (ctest -LE slow skips them).
set(SLOW_TESTS mp3c_test pd2e_test)
file(GLOB TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
foreach(src ${TESTS})
  get_filename_component(name ${src} NAME_WE)
  if(name IN_LIST SLOW_TESTS)
    add_executable(apps_${name} ${src})
    target_link_libraries(apps_${name} PRIVATE dmoc_app dmoc_testing GTest::gtest_main)
    gtest_discover_tests(apps_${name} DISCOVERY_TIMEOUT 60
                         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} PROPERTIES LABELS slow)
  else()
    dmoc_add_test(apps_${name} SOURCES ${src} LIBS dmoc_app dmoc_testing)
  endif()
  target_compile_definitions(apps_${name} PRIVATE DMOC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                             DMOC_BINARY="$<TARGET_FILE:dmoc>" DMOC_VERSION="${PROJECT_VERSION}")
endforeach()
# The MPI batch test skips itself when dmoc was built without MPI.
if(DMOC_MPI)
  target_compile_definitions(apps_batch_mpi_test PRIVATE DMOC_HAVE_MPI=1)
endif()
