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
