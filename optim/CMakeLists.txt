# The constrained optimiser layer shared by mechanism design (design/) and constrained optimal
# control (ocp/): a ConstrainedProblem (variables with bounds, a cost, equality and inequality
# constraints with gradients) and its minimisers, gradient projection with an active set and
# IPOPT (when pkg-config finds it); and the sparse NLP with exact derivatives (sparse_nlp.h) that
# IPOPT solves in full Newton mode (sparse_ipopt_solver.h, the lifted transcription's solver).
# Depends on Eigen, fmt and IPOPT only.
file(GLOB OPTIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
pkg_check_modules(IPOPT QUIET IMPORTED_TARGET ipopt)
if(NOT IPOPT_FOUND)
  message(STATUS "optim: pkg-config ipopt not found, the IPOPT minimiser is left out")
  list(REMOVE_ITEM OPTIM_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/ipopt_minimizer.cc
       ${CMAKE_CURRENT_SOURCE_DIR}/sparse_ipopt_solver.cc)
endif()
add_library(dmoc_optim STATIC ${OPTIM_SOURCES})
dmoc_precompile_headers(dmoc_optim)
target_link_libraries(dmoc_optim PUBLIC Eigen3::Eigen fmt::fmt)
target_include_directories(dmoc_optim PUBLIC ${PROJECT_SOURCE_DIR})
if(IPOPT_FOUND)
  target_link_libraries(dmoc_optim PUBLIC PkgConfig::IPOPT)
  target_compile_definitions(dmoc_optim PUBLIC DMOC_HAVE_IPOPT=1)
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
    target_link_libraries(dmoc_optim INTERFACE
                          "-Wl,--push-state,--no-as-needed,${DMOC_OPENBLAS},--pop-state"
                          "-Wl,-rpath,${DMOC_OPENBLAS_DIR}")
  else()
    message(STATUS "optim: libopenblas0-serial not found, MUMPS uses the system BLAS")
  endif()
endif()
