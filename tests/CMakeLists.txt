include(GoogleTest)
# One gtest binary per test file: dmoc_add_test(name SOURCES src... LIBS libs...)
function(dmoc_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
endfunction()

# Add a folder's tests only when the library they test exists (the tree grows folder by folder).
set(_libs_dae dmoc_testing)
set(_libs_ocp dmoc_testing)
set(_libs_problems dmoc_problems)
set(_libs_design dmoc_design)
set(_libs_optim dmoc_optim)
set(_libs_apps dmoc_app)
set(_libs_fuzz dmoc_app)
foreach(dir optim dae ocp design problems apps fuzz)
  file(GLOB _srcs ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*_test.cc)
  if(_srcs AND TARGET ${_libs_${dir}})
    add_subdirectory(${dir})
  endif()
endforeach()

# The build identity a batch row records (cmake/build_identity.cmake) changes with the code only.
add_test(NAME BuildIdentity.ChangesWithTheCodeOnly
         COMMAND ${CMAKE_COMMAND} -DSCRIPT=${PROJECT_SOURCE_DIR}/cmake/build_identity.cmake
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/build_identity_test
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/build_identity_test.cmake)
