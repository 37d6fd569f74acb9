# Accuracy of the forward integration against the minimal-coordinate models, both formulations,
# several tolerances: bench/results/forward_accuracy.md (docs/benchmarks.md §2) is its output.
if(TARGET dmoc_problems)
  add_executable(forward_accuracy forward_accuracy.cc)
  target_link_libraries(forward_accuracy PRIVATE dmoc_testing dmoc_problems)
endif()
# Cost of one forward simulation (time, steps, evaluations) on the catalogue models, with the
# running cost integrated as ocp:: does it.
if(TARGET dmoc_ocp)
  add_executable(forward_cost forward_cost.cc)
  target_link_libraries(forward_cost PRIVATE dmoc_testing)
endif()
# Cost of one objective evaluation with gradient (forward + adjoint) on PD-2b and MP-3b.
if(TARGET dmoc_ocp)
  add_executable(gradient_cost gradient_cost.cc)
  target_link_libraries(gradient_cost PRIVATE dmoc_testing)
endif()
