# The dmoc command line: problem files -> models -> solves, and the outputs. Every .cc here but
# main.cc joins dmoc_app, so the tests link the same code the executable runs.
file(GLOB APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
list(REMOVE_ITEM APP_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cc)
add_library(dmoc_app STATIC ${APP_SOURCES})
target_include_directories(dmoc_app PUBLIC ${PROJECT_SOURCE_DIR})
# The version a batch row records: a re-run reruns the jobs another version finished.
target_compile_definitions(dmoc_app PRIVATE DMOC_VERSION="${PROJECT_VERSION}")
target_link_libraries(dmoc_app PUBLIC dmoc_dae dmoc_design yaml-cpp nlohmann_json::nlohmann_json CLI11::CLI11
                      fmt::fmt PkgConfig::CAIRO Threads::Threads)
foreach(lib dmoc_ocp dmoc_problems)
  if(TARGET ${lib})
    target_link_libraries(dmoc_app PUBLIC ${lib})
    string(TOUPPER ${lib} _upper)
    target_compile_definitions(dmoc_app PUBLIC HAVE_${_upper}=1)
  endif()
endforeach()

add_executable(dmoc main.cc)
target_link_libraries(dmoc PRIVATE dmoc_app)
target_compile_definitions(dmoc PRIVATE DMOC_VERSION="${PROJECT_VERSION}")
