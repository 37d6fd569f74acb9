// ProblemSpec + its model -> ocp::Problem: the cost terms by index, the control settings, the
// initial state and its held entries. Cost terms are named by their path in the file
// ("cost.running.1"), so ocp::Problem::Validate's messages point back into the file.
#pragma once

#include <memory>

#include "apps/problem_spec.h"
#include "dae/descriptor_model.h"
#include "ocp/problem/problem.h"

namespace apps {

// Throws common::InputError with the file in front (a reaction component the joint lacks, ...).
ocp::Problem BuildProblem(const ProblemSpec& spec,
                          std::shared_ptr<const dae::DescriptorModel> model);

}  // namespace apps
