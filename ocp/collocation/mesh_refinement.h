// Mesh refinement of the lifted transcription (docs/lifted-transcription.md §6).
//
// The error estimate of mesh interval i is the adjoint-weighted defect of the collocated
// dynamics between the stages,
//
//     eta_i = h_i sum_m w_m sum_n |a_n(s_m)| |F_n(s_m)|,
//
// F = (R_q, R_v) the residual of the collocation polynomials (CollocationNlp::Defect) at the
// midpoints s_m of (0, c_1), (c_1, c_2), (c_2, 1), w_m the lengths of those pieces and a the
// costate estimate of the stage ending the piece (its multipliers over the quadrature weight).
// To first order the NLP's J error is the integral of a^T F (the dual-weighted residual), so
// eta_i bounds interval i's share of it. Refinement doubles the subintervals of the control
// intervals whose share exceeds the tolerance equidistributed over the control grid.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "ocp/collocation/collocation_mesh.h"
#include "ocp/collocation/collocation_nlp.h"

namespace ocp {
namespace collocation {

// One eta_i per mesh interval of nlp's mesh; x the NLP's solution, y its constraint multipliers.
std::vector<double> IntervalErrorEstimates(const CollocationNlp& nlp, const Eigen::VectorXd& x,
                                           const Eigen::VectorXd& y);

// The subinterval counts of the next mesh: control intervals whose summed eta exceeds
// allowed / (number of control intervals) get twice as many; when none does (the estimate
// says the mesh is fine but the measured error is not) those with at least half the largest
// sum do.
// Counts are capped at max_subintervals; returns the mesh's own counts when nothing can grow.
std::vector<int> RefinedSubintervals(const CollocationMesh& mesh, const std::vector<double>& eta,
                                     double allowed, int max_subintervals);

}  // namespace collocation
}  // namespace ocp
