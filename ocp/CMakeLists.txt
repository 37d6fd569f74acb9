# The optimal control layer, grouped by role: problem/ (the problem, its cost terms and the
# control basis), adjoint/ (the adjoint DAE and the gradient), objective/ (J(c) and dJ/dc for the
# optimisers), minimizers/ (the optimisers and their line searches); solve.h at the top.
file(GLOB_RECURSE OCP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(dmoc_ocp STATIC ${OCP_SOURCES})
target_link_libraries(dmoc_ocp PUBLIC dmoc_dae dmoc_optim)
# The lifted transcription (collocation/) solves its NLP with IPOPT.
pkg_check_modules(OCP_IPOPT REQUIRED IMPORTED_TARGET ipopt)
target_link_libraries(dmoc_ocp PRIVATE PkgConfig::OCP_IPOPT)
# IPOPT's MUMPS spends most of a collocation solve in dgemm (docs/lifted-transcription.md §3),
# and the BLAS it names is the system's libblas.so.3, Debian's reference BLAS unless another is
# selected. Debian's serial OpenBLAS (libopenblas0-serial, scripts/packages) linked into every
# program ahead of it is the one whose dgemm_ is bound (the executable's own libraries come
# first in the symbol lookup), whatever the system's choice: CH-16's IPOPT time 9.0 -> 3.2 s.
find_library(DMOC_OPENBLAS NAMES libopenblas.so.0 openblas
             PATHS /usr/lib/x86_64-linux-gnu/openblas-serial NO_DEFAULT_PATH)
if(DMOC_OPENBLAS)
  # As linker flags, not as a library path: CMake would put its directory, which also holds an
  # OpenBLAS libblas.so.3 and liblapack.so.3, on every program's search path.
  get_filename_component(DMOC_OPENBLAS_DIR ${DMOC_OPENBLAS} DIRECTORY)
  target_link_libraries(dmoc_ocp INTERFACE
                        "-Wl,--push-state,--no-as-needed,${DMOC_OPENBLAS},--pop-state"
                        "-Wl,-rpath,${DMOC_OPENBLAS_DIR}")
else()
  message(STATUS "ocp: libopenblas0-serial not found, MUMPS uses the system BLAS")
endif()
