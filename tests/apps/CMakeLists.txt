file(GLOB TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
foreach(src ${TESTS})
  get_filename_component(name ${src} NAME_WE)
  dmoc_add_test(apps_${name} SOURCES ${src} LIBS dmoc_app dmoc_testing)
  target_compile_definitions(apps_${name} PRIVATE DMOC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                             DMOC_BINARY="$<TARGET_FILE:dmoc>" DMOC_VERSION="${PROJECT_VERSION}")
endforeach()
