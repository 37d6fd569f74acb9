file(GLOB TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
foreach(src ${TESTS})
  get_filename_component(name ${src} NAME_WE)
  dmoc_add_test(design_${name} SOURCES ${src} LIBS dmoc_design
                $<$<TARGET_EXISTS:dmoc_problems>:dmoc_problems>
                $<$<TARGET_EXISTS:dmoc_app>:dmoc_app>)
endforeach()
