#include "apps/reference_builder.h"

#include "common/input_error.h"
#include "apps/reference_mapper.h"

namespace apps {

problems::ReferenceProblem BuildReferenceProblem(const LoadedProblem& p) {
  if (p.spec.reference_model.empty()) {
    throw common::InputError(p.spec.file, "names no minimal-coordinate model (reference.model)");
  }
  return ReferenceMapper(p.spec).Build();
}

}  // namespace apps
