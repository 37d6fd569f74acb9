// The private parts of CollocationNlp shared by its two source files (values, derivatives).
#pragma once

#include <vector>

#include <Eigen/Core>

#include "ocp/collocation/collocation_nlp.h"

namespace ocp {
namespace collocation {

struct CollocationNlp::Elements {
  struct ConstraintMap {
    std::vector<int> coords;  // global coordinate index of each local coordinate
    int offset = 0, size = 0;
  };
  std::vector<ConstraintMap> constraints;
  std::vector<std::vector<int>> forces;
};

struct CollocationNlp::Stage {
  Eigen::VectorXd q, v, lambda, mu, u;
  dae::ModelData data;
  std::vector<dae::ConstraintData> constraint;
  std::vector<dae::ForceData> force;
  std::vector<Eigen::VectorXd> cq, cv, fq, fv;  // local coordinates and velocities
};

}  // namespace collocation
}  // namespace ocp
