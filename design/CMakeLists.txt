# The mechanism design layer (Sohoni-Haug): driven-mechanism analyses on an input grid and design
# functionals with adjoint sensitivities, posed as an optim::ConstrainedProblem (design_nlp) for
# the shared constrained minimisers of optim/.
file(GLOB DESIGN_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(dmoc_design STATIC ${DESIGN_SOURCES})
dmoc_precompile_headers(dmoc_design)
target_link_libraries(dmoc_design PUBLIC dmoc_dae dmoc_optim fmt::fmt)
target_include_directories(dmoc_design PUBLIC ${PROJECT_SOURCE_DIR})
