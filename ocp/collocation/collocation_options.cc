#include "ocp/collocation/collocation_options.h"

#include <cmath>

namespace ocp {

const char* TranscriptionName(Transcription t) {
  return t == Transcription::kCollocation ? "collocation" : "shooting";
}

bool ParseTranscription(const std::string& name, Transcription* t) {
  if (name == "shooting") {
    *t = Transcription::kShooting;
  } else if (name == "collocation") {
    *t = Transcription::kCollocation;
  } else {
    return false;
  }
  return true;
}

namespace collocation {

bool CollocationOptions::IsValid(std::string* error) const {
  auto fail = [error](const std::string& what) {
    if (error) *error = "SolverOptions.collocation." + what;
    return false;
  };
  if (subintervals < 1) return fail("subintervals = " + std::to_string(subintervals) + ": must be >= 1");
  if (!(tolerance > 0.0) || !std::isfinite(tolerance))
    return fail("tolerance = " + std::to_string(tolerance) + ": must be positive");
  if (!(refinement_tolerance >= 0.0) || !std::isfinite(refinement_tolerance))
    return fail("refinement_tolerance = " + std::to_string(refinement_tolerance) +
                ": must be >= 0");
  if (max_refinements < 0)
    return fail("max_refinements = " + std::to_string(max_refinements) + ": must be >= 0");
  if (max_subintervals < subintervals)
    return fail("max_subintervals = " + std::to_string(max_subintervals) +
                ": must be >= subintervals (" + std::to_string(subintervals) + ")");
  return true;
}

}  // namespace collocation
}  // namespace ocp
