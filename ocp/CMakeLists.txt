# The optimal control layer, grouped by role: problem/ (the problem, its cost terms and the
# control basis), adjoint/ (the adjoint DAE and the gradient), objective/ (J(c) and dJ/dc for the
# optimisers), minimizers/ (the optimisers and their line searches); solve.h at the top.
file(GLOB_RECURSE OCP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(dmoc_ocp STATIC ${OCP_SOURCES})
dmoc_precompile_headers(dmoc_ocp)
target_link_libraries(dmoc_ocp PUBLIC dmoc_dae dmoc_optim)
# The lifted transcription (collocation/) solves its NLP with optim's sparse IPOPT solver, so
# IPOPT is required here.
pkg_check_modules(OCP_IPOPT REQUIRED IMPORTED_TARGET ipopt)
target_link_libraries(dmoc_ocp PRIVATE PkgConfig::OCP_IPOPT)
