#include "ocp/collocation/collocation_mesh.h"

#include <stdexcept>

#include "ocp/collocation/radau_iia.h"

namespace ocp {
namespace collocation {

CollocationMesh::CollocationMesh(const ControlParameterization& control,
                                 std::vector<int> subintervals)
    : subintervals_(std::move(subintervals)) {
  if (static_cast<int>(subintervals_.size()) != control.intervals())
    throw std::invalid_argument("CollocationMesh: one count per control interval expected");
  const std::vector<double>& nodes = control.nodes();
  for (int k = 0; k < control.intervals(); ++k) {
    const int m = subintervals_[k];
    if (m < 1) throw std::invalid_argument("CollocationMesh: a count below 1");
    const double h = (nodes[k + 1] - nodes[k]) / m;
    for (int i = 0; i < m; ++i) {
      // The last subinterval ends exactly on the next node.
      const double t = nodes[k] + i * h;
      const double end = i + 1 == m ? nodes[k + 1] : nodes[k] + (i + 1) * h;
      intervals_.push_back({t, end - t, end, k});
    }
  }
}

CollocationMesh CollocationMesh::Uniform(const ControlParameterization& control, int subintervals) {
  return CollocationMesh(control, std::vector<int>(control.intervals(), subintervals));
}

double CollocationMesh::StageTime(int i, int j) const {
  const MeshInterval& m = intervals_[i];
  return j == 2 ? m.end : m.t + Radau().c[j] * m.h;
}

std::vector<double> CollocationMesh::StageTimes() const {
  std::vector<double> t;
  t.reserve(3 * intervals_.size());
  for (int i = 0; i < size(); ++i)
    for (int j = 0; j < 3; ++j) t.push_back(StageTime(i, j));
  return t;
}

}  // namespace collocation
}  // namespace ocp
