// A problem file with design variables or a free final time as an ocp::ProblemFamily
// (docs/free-time-and-codesign.md): the file read again at every (p, tf) the optimiser asks for,
// and once more per variable with that variable's derivatives recorded (ParseOptions), which
// BuildProblemTangent turns into the problem's tangent. Reading is milliseconds against an
// integration's tenths of seconds, and it keeps every expression of the file exact.
#pragma once

#include <string>

#include <yaml-cpp/yaml.h>

#include "apps/problem_spec.h"
#include "ocp/objective/parametric_objective.h"

namespace apps {

class FileProblemFamily : public ocp::ProblemFamily {
 public:
  // tree: the resolved tree of the file (ReadProblemFile's), spec: what it gave at the start.
  FileProblemFamily(YAML::Node tree, std::string file, const ProblemSpec& spec);
  void Build(const Eigen::VectorXd& p, double tf, ocp::Problem* problem,
             std::vector<ocp::ProblemTangent>* tangents,
             std::vector<ocp::TerminalConstraintTangent>* final_time) const override;
  // The file's variables and final time as the optimiser's design space.
  ocp::DesignSpace Space() const;
  // Whether the file has anything beyond the control to optimise.
  static bool Needed(const ProblemSpec& spec) {
    return spec.free_final_time || !spec.variables.empty();
  }

 private:
  YAML::Node tree_;
  std::string file_;
  ProblemSpec spec_;
};

}  // namespace apps
