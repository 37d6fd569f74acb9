#include "ocp/collocation/mesh_refinement.h"

#include <algorithm>

#include "ocp/collocation/radau_iia.h"

namespace ocp {
namespace collocation {

std::vector<double> IntervalErrorEstimates(const CollocationNlp& nlp, const Eigen::VectorXd& x,
                                           const Eigen::VectorXd& y) {
  const RadauIIA& rule = Radau();
  const int nq = nlp.v_index(0) - nlp.q_index(0);
  const double left[3] = {0.0, rule.c[0], rule.c[1]};
  std::vector<double> eta(nlp.mesh().size(), 0.0);
  for (int i = 0; i < nlp.mesh().size(); ++i) {
    const double h = nlp.mesh().interval(i).h;
    for (int m = 0; m < 3; ++m) {
      const double length = rule.c[m] - left[m];
      const int point = 3 * i + m;
      const Eigen::VectorXd a = y.segment(nlp.row_index(point), 2 * nq) / (h * rule.b[m]);
      const Eigen::VectorXd f = nlp.Defect(x, i, left[m] + 0.5 * length);
      eta[i] += h * length * a.cwiseAbs().dot(f.cwiseAbs());
    }
  }
  return eta;
}

std::vector<int> RefinedSubintervals(const CollocationMesh& mesh, const std::vector<double>& eta,
                                     double allowed, int max_subintervals) {
  std::vector<int> counts = mesh.subintervals();
  std::vector<double> share(counts.size(), 0.0);
  for (int i = 0; i < mesh.size(); ++i) share[mesh.interval(i).control_interval] += eta[i];
  const double target = allowed / static_cast<double>(counts.size());
  bool grown = false;
  for (size_t k = 0; k < counts.size(); ++k) {
    if (share[k] > target && counts[k] < max_subintervals) {
      counts[k] = std::min(2 * counts[k], max_subintervals);
      grown = true;
    }
  }
  if (grown) return counts;
  double largest = 0.0;
  for (size_t k = 0; k < counts.size(); ++k)
    if (counts[k] < max_subintervals) largest = std::max(largest, share[k]);
  for (size_t k = 0; k < counts.size(); ++k)
    if (counts[k] < max_subintervals && share[k] >= 0.5 * largest)
      counts[k] = std::min(2 * counts[k], max_subintervals);
  return counts;
}

}  // namespace collocation
}  // namespace ocp
