# The Python module dmoc (docs/python.md): the extension dmoc._dmoc on the command line's own
# library (dmoc_app), and the package around it, assembled in build/python/dmoc so that
# PYTHONPATH=build/python imports it.
set(DMOC_PYTHON_DIR ${CMAKE_BINARY_DIR}/python)

# A shared module links the static libraries: they need position-independent code.
foreach(lib dmoc_app dmoc_dae dmoc_ocp dmoc_optim dmoc_design dmoc_problems dmoc_problems_collocation)
  if(TARGET ${lib})
    set_target_properties(${lib} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  endif()
endforeach()

pybind11_add_module(dmoc_python MODULE NO_EXTRAS dmoc_module.cc design.cc errors.cc interruptible.cc result.cc)
target_link_libraries(dmoc_python PRIVATE dmoc_app)
set_target_properties(dmoc_python PROPERTIES OUTPUT_NAME _dmoc
                      LIBRARY_OUTPUT_DIRECTORY ${DMOC_PYTHON_DIR}/dmoc)

# The package's Python files, copied next to the extension whenever they change.
set(_package_files __init__.py __init__.pyi py.typed)
set(_copied)
foreach(f ${_package_files})
  add_custom_command(OUTPUT ${DMOC_PYTHON_DIR}/dmoc/${f}
                     COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/dmoc/${f}
                             ${DMOC_PYTHON_DIR}/dmoc/${f}
                     DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/dmoc/${f})
  list(APPEND _copied ${DMOC_PYTHON_DIR}/dmoc/${f})
endforeach()
add_custom_target(dmoc_python_package ALL DEPENDS ${_copied})
add_dependencies(dmoc_python dmoc_python_package)

# pytest (python/tests) in ctest, from the source tree like the gtest binaries, comparing with
# the dmoc executable of this build.
add_test(NAME python_pytest
         COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(python_pytest PROPERTIES
                     ENVIRONMENT "PYTHONPATH=${DMOC_PYTHON_DIR};DMOC_EXE=$<TARGET_FILE:dmoc>;MPLBACKEND=Agg"
                     TIMEOUT 300)
