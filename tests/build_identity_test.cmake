# ctest BuildIdentity.ChangesWithTheCodeOnly: cmake/build_identity.cmake on a small tree in
# WORK_DIR gives the same identity for the same sources and configuration, another one after any
# change of a source (edited, added) or of the configuration, and the same after a change of
# what is not code (docs, problem files, tests). An unchanged identity leaves the file untouched.
# Usage: cmake -DSCRIPT=cmake/build_identity.cmake -DWORK_DIR=<scratch dir> -P this file
set(_tree ${WORK_DIR}/tree)
set(_out ${WORK_DIR}/build_identity.cc)
file(REMOVE_RECURSE ${WORK_DIR})
file(WRITE ${_tree}/CMakeLists.txt "project(x)\n")
file(WRITE ${_tree}/apps/a.cc "int A() { return 1; }\n")
file(WRITE ${_tree}/dae/sub/b.h "int B();\n")
file(WRITE ${_tree}/docs/notes.md "text\n")
file(WRITE ${_tree}/apps/p.yaml "tf: 1\n")
file(WRITE ${_tree}/tests/t_test.cc "int T();\n")

function(identity config result)
  execute_process(COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${_tree} -DOUTPUT=${_out}
                          -DCODE_DIRS=apps,dae "-DBUILD_TEXT=${config}" -P ${SCRIPT}
                  RESULT_VARIABLE _rc)
  if(NOT _rc EQUAL 0)
    message(FATAL_ERROR "build_identity.cmake failed (${_rc})")
  endif()
  file(STRINGS ${_out} _line REGEX "return \"[0-9a-f]+\"")
  string(REGEX MATCH "return \"([0-9a-f]+)\"" _match "${_line}")
  set(_id "${CMAKE_MATCH_1}")
  string(LENGTH "${_id}" _n)
  if(NOT _n EQUAL 16)
    message(FATAL_ERROR "no 16-digit identity in ${_out}: '${_line}'")
  endif()
  set(${result} ${_id} PARENT_SCOPE)
endfunction()

function(expect what a op b)
  if(op STREQUAL "same" AND NOT a STREQUAL b)
    message(FATAL_ERROR "${what}: the identity changed (${a} -> ${b})")
  elseif(op STREQUAL "differs" AND a STREQUAL b)
    message(FATAL_ERROR "${what}: the identity did not change (${a})")
  endif()
endfunction()

identity("clang -O1" first)
file(TIMESTAMP ${_out} _written "%s")
execute_process(COMMAND ${CMAKE_COMMAND} -E sleep 1.1)
identity("clang -O1" again)
expect("the same tree" ${first} same ${again})
file(TIMESTAMP ${_out} _rewritten "%s")
if(NOT _written STREQUAL _rewritten)
  message(FATAL_ERROR "an unchanged identity rewrote ${_out} (its users would recompile)")
endif()

file(WRITE ${_tree}/docs/notes.md "other text\n")
file(WRITE ${_tree}/apps/p.yaml "tf: 2\n")
file(WRITE ${_tree}/tests/t_test.cc "int T2();\n")
identity("clang -O1" not_code)
expect("docs, problem files and tests changed" ${first} same ${not_code})

identity("gcc -O3" other_flags)
expect("another configuration" ${first} differs ${other_flags})

file(WRITE ${_tree}/apps/a.cc "int A() { return 2; }\n")
identity("clang -O1" edited)
expect("a source edited" ${first} differs ${edited})

file(WRITE ${_tree}/dae/sub/c.cc "int C() { return 3; }\n")
identity("clang -O1" added)
expect("a source added in a subfolder" ${edited} differs ${added})

file(WRITE ${_tree}/CMakeLists.txt "project(y)\n")
identity("clang -O1" cmake_changed)
expect("the top-level CMakeLists.txt changed" ${added} differs ${cmake_changed})
message(STATUS "build identity: ${first} ${edited} ${added} ${cmake_changed}")
