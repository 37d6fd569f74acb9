# The dmoc command line: problem files -> models -> solves, and the outputs. Every .cc here but
# main.cc joins dmoc_app, so the tests link the same code the executable runs.
file(GLOB APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
list(REMOVE_ITEM APP_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cc)
add_library(dmoc_app STATIC ${APP_SOURCES})
dmoc_precompile_headers(dmoc_app <fmt/format.h> <nlohmann/json.hpp> <yaml-cpp/yaml.h>)
target_include_directories(dmoc_app PUBLIC ${PROJECT_SOURCE_DIR})
# The version a batch row records: a re-run reruns the jobs another version finished.
target_compile_definitions(dmoc_app PRIVATE DMOC_VERSION="${PROJECT_VERSION}")
# ... and the build identity with it (apps/build_identity.h): a hash of the code, regenerated at
# every build (cheap: it hashes the sources and rewrites the file only when the hash changed), so
# a re-run also reruns the jobs that a build of other code with the same version finished.
set(_identity_cc ${CMAKE_CURRENT_BINARY_DIR}/build_identity.cc)
string(TOUPPER "${CMAKE_BUILD_TYPE}" _type)
set(_identity_command ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${_identity_cc}
    -DCODE_DIRS=common,dae,ocp,design,testing,problems,apps
    "-DBUILD_TEXT=${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION} ${CMAKE_BUILD_TYPE} \
${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${_type}} sanitize=${DMOC_SANITIZE} \
fuzz=${DMOC_FUZZ} sundials=${SUNDIALS_VERSION} eigen=${Eigen3_VERSION}"
    -P ${PROJECT_SOURCE_DIR}/cmake/build_identity.cmake)
execute_process(COMMAND ${_identity_command})  # so that the file exists before the first build
add_custom_target(dmoc_build_identity COMMAND ${_identity_command} BYPRODUCTS ${_identity_cc}
                  VERBATIM)
target_sources(dmoc_app PRIVATE ${_identity_cc})
add_dependencies(dmoc_app dmoc_build_identity)
target_link_libraries(dmoc_app PUBLIC dmoc_dae dmoc_design yaml-cpp nlohmann_json::nlohmann_json CLI11::CLI11
                      fmt::fmt PkgConfig::CAIRO Threads::Threads)
foreach(lib dmoc_ocp dmoc_problems dmoc_problems_collocation)
  if(TARGET ${lib})
    target_link_libraries(dmoc_app PUBLIC ${lib})
    string(TOUPPER ${lib} _upper)
    target_compile_definitions(dmoc_app PUBLIC HAVE_${_upper}=1)
  endif()
endforeach()

add_executable(dmoc main.cc)
target_link_libraries(dmoc PRIVATE dmoc_app)
target_compile_definitions(dmoc PRIVATE DMOC_VERSION="${PROJECT_VERSION}")

# MPI for dmoc batch under mpirun (apps/batch_mpi.h): on when an MPI (Debian: libopenmpi-dev) is
# found. Only apps/batch_mpi.cc includes mpi.h; without MPI the batch runs as one rank.
find_package(MPI COMPONENTS C QUIET)
option(DMOC_MPI "dmoc batch on MPI ranks (mpirun)" ${MPI_C_FOUND})
if(DMOC_MPI)
  find_package(MPI REQUIRED COMPONENTS C)
  set_source_files_properties(batch_mpi.cc PROPERTIES
                              INCLUDE_DIRECTORIES "${MPI_C_INCLUDE_DIRS}"
                              COMPILE_DEFINITIONS DMOC_HAVE_MPI=1)
  target_link_libraries(dmoc_app PRIVATE $<LINK_ONLY:MPI::MPI_C>)
endif()
