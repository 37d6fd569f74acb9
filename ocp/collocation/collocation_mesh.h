// The collocation mesh: every control interval [t_k, t_k+1] split into subintervals(k) equal
// mesh intervals, so that the control is one polynomial on each mesh interval (the collocation
// rule's order is not spoilt by a kink of u inside an interval).
#pragma once

#include <vector>

#include "ocp/problem/control_parameterization.h"

namespace ocp {
namespace collocation {

struct MeshInterval {
  double t = 0.0;            // begin
  double h = 0.0;            // length
  double end = 0.0;          // t + h, exactly the next control node for the last subinterval
  int control_interval = 0;  // the control interval containing it
};

class CollocationMesh {
 public:
  // subintervals: one count >= 1 per control interval (std::invalid_argument otherwise).
  CollocationMesh(const ControlParameterization& control, std::vector<int> subintervals);
  // The same count in every control interval.
  static CollocationMesh Uniform(const ControlParameterization& control, int subintervals);

  int size() const { return static_cast<int>(intervals_.size()); }
  const MeshInterval& interval(int i) const { return intervals_[i]; }
  const std::vector<int>& subintervals() const { return subintervals_; }
  // Stage j (0..2) of mesh interval i.
  double StageTime(int i, int j) const;
  // Every stage time, increasing (3 per mesh interval; the last of each is its end).
  std::vector<double> StageTimes() const;

 private:
  std::vector<int> subintervals_;
  std::vector<MeshInterval> intervals_;
};

}  // namespace collocation
}  // namespace ocp
