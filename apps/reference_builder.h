// ProblemSpec -> problems::ReferenceProblem for `dmoc reference`: the file's `reference.model`
// names the minimal-coordinate family (sliding_masses, pendulum, manipulator, chain), and the
// family's data are read from the file itself (masses, lengths, stiffnesses, initial state,
// tf, weights, targets), so `--set` reaches the reference too. The file must have the family's
// shape (bodies, joints, uniform-rod inertias, which multipliers the cost counts, terminal
// targets on the reference's q(theta_target)); anything the reference cannot represent is a
// common::InputError naming the file and the first entry that differs: a force element the
// family does not have (pendulum, manipulator and chain have none; the sliding masses their two
// ground springs), an input of another type or body or with a reaction body (the families'
// inputs are absolute torques on each link, or the force along x on mass 1), a joint more or
// of another kind, a non-uniform-rod inertia, gravity off the -y axis.
#pragma once

#include "apps/loaded_problem.h"

#include "problems/reference/reference_problem.h"

namespace apps {

problems::ReferenceProblem BuildReferenceProblem(const LoadedProblem& p);

}  // namespace apps
