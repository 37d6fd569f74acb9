// ProblemSpec + its model -> ocp::Problem: the cost terms by index, the control settings, the
// initial state and its held entries. Cost terms are named by their path in the file
// ("cost.running.1"), so ocp::Problem::Validate's messages point back into the file.
#pragma once

#include <map>
#include <memory>
#include <string>

#include "apps/problem_spec.h"
#include "dae/descriptor_model.h"
#include "ocp/problem/problem.h"
#include "ocp/problem/problem_tangent.h"

namespace apps {

// Throws common::InputError with the file in front (a reaction component the joint lacks, ...).
ocp::Problem BuildProblem(const ProblemSpec& spec,
                          std::shared_ptr<const dae::DescriptorModel> model);

// The derivative of the problem BuildProblem makes from spec along one design variable, from
// the derivatives of the file's numbers by path (ParseOptions::tangents): masses, inertias,
// joint and force-element data, gravity, the initial state and the cost terms' weights and
// targets. Throws common::InputError naming the entry when the variable moves a number these
// sensitivities do not cover (a translational joint's data, the horizon, the control bounds,
// a final-time weight), rather than give a wrong derivative.
ocp::ProblemTangent BuildProblemTangent(const ProblemSpec& spec, const ocp::Problem& problem,
                                        const std::map<std::string, double>& tangents,
                                        const std::string& variable);

}  // namespace apps
