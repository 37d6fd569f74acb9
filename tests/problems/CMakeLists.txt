# Tests that take more than a few seconds carry the ctest label "slow" (ctest -LE slow skips them).
set(SLOW_TESTS reference_chain_test)
file(GLOB TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
foreach(src ${TESTS})
  get_filename_component(name ${src} NAME_WE)
  if(name MATCHES "^collocation_")
    # The collocation reference needs IPOPT (problems/CMakeLists.txt).
    if(TARGET dmoc_problems_collocation)
      dmoc_add_test(problems_${name} SOURCES ${src} LIBS dmoc_problems_collocation)
    endif()
  elseif(name IN_LIST SLOW_TESTS)
    add_executable(problems_${name} ${src})
    target_link_libraries(problems_${name} PRIVATE dmoc_problems GTest::gtest_main)
    gtest_discover_tests(problems_${name} DISCOVERY_TIMEOUT 60
                         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} PROPERTIES LABELS slow)
  else()
    dmoc_add_test(problems_${name} SOURCES ${src} LIBS dmoc_problems)
  endif()
endforeach()
