// The choice of transcription and the lifted transcription's options (part of
// ocp::SolverOptions; the problem file's `solver.transcription` and `solver.collocation`).
#pragma once

#include <string>

namespace ocp {

// kShooting: single shooting on IDAS with the adjoint gradient (ocp::Minimize);
// kCollocation: the lifted transcription (ocp/collocation/collocation_nlp.h) solved by IPOPT.
enum class Transcription { kShooting, kCollocation };

const char* TranscriptionName(Transcription t);  // "shooting" | "collocation"
bool ParseTranscription(const std::string& name, Transcription* t);

namespace collocation {

struct CollocationOptions {
  // Radau IIA mesh intervals per control interval (the mesh refines the control grid, so u is
  // one polynomial on every mesh interval).
  int subintervals = 1;
  // IPOPT's scaled KKT tolerance and its constraint-violation tolerance.
  double tolerance = 1e-10;
  // Mesh refinement (mesh_refinement.h): 0 solves on the mesh above only; > 0 refines it
  // until the NLP's J and the J of its control re-simulated by IDAS agree to this relative
  // tolerance (|J_nlp - J_sim| <= tol max(1, |J_sim|)), at most max_refinements times, no
  // control interval split into more than max_subintervals.
  double refinement_tolerance = 0.0;
  int max_refinements = 6;
  int max_subintervals = 64;

  bool IsValid(std::string* error) const;
};

}  // namespace collocation

struct TranscriptionOptions {
  Transcription transcription = Transcription::kShooting;
  collocation::CollocationOptions collocation;
};

}  // namespace ocp
