file(GLOB TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
foreach(src ${TESTS})
  get_filename_component(name ${src} NAME_WE)
  dmoc_add_test(apps_${name} SOURCES ${src} LIBS dmoc_app dmoc_testing)
  target_compile_definitions(apps_${name} PRIVATE DMOC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                             DMOC_BINARY="$<TARGET_FILE:dmoc>" DMOC_VERSION="${PROJECT_VERSION}")
endforeach()
# The MPI batch test skips itself when dmoc was built without MPI.
if(DMOC_MPI)
  target_compile_definitions(apps_batch_mpi_test PRIVATE DMOC_HAVE_MPI=1)
endif()
