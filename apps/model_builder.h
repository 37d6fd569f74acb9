// ProblemSpec -> dae::DescriptorModel (finalized), and the name -> index maps the rest of the
// command line needs. Bodies, joints, force elements and inputs are added in file order, so q,
// lambda and u follow the file: q = [body1.x, body1.y, body1.theta, body2.x, ...].
#pragma once

#include <string>
#include <vector>

#include "apps/problem_spec.h"
#include "dae/descriptor_model.h"

namespace apps {

// Builds and finalizes the model. A common::InputError from the model (a redundant joint, ...) is
// re-thrown with the file in front: "<file>: joint 'tie': ...".
dae::DescriptorModel BuildModel(const ProblemSpec& spec);

// Indices of the held coordinates (into q) and velocities (into v) of spec.initial_state.
void HeldIndices(const ProblemSpec& spec, std::vector<int>* held_q, std::vector<int>* held_v);

// Index of a name in a list, -1 if absent.
int IndexOf(const std::vector<std::string>& names, const std::string& name);

// Runs f and re-throws a common::InputError whose `where` lacks the file with the file in front.
template <typename F>
auto WithFile(const std::string& file, F&& f) -> decltype(f());

}  // namespace apps

#include "common/input_error.h"

namespace apps {
template <typename F>
auto WithFile(const std::string& file, F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const common::InputError& e) {
    if (e.where().compare(0, file.size(), file) == 0) throw;
    throw common::InputError(e.where().empty() ? file : file + ": " + e.where(), e.problem());
  }
}
}  // namespace apps
