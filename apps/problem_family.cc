#include "apps/problem_family.h"

#include <map>
#include <memory>

#include "apps/constraint_tangent.h"
#include "apps/model_builder.h"
#include "apps/problem_builder.h"
#include "apps/problem_file.h"
#include "common/input_error.h"

namespace apps {

FileProblemFamily::FileProblemFamily(YAML::Node tree, std::string file, const ProblemSpec& spec)
    : tree_(std::move(tree)), file_(std::move(file)), spec_(spec) {}

ocp::DesignSpace FileProblemFamily::Space() const {
  ocp::DesignSpace s;
  s.free_final_time = spec_.free_final_time;
  if (s.free_final_time) {
    s.tf_start = spec_.tf;
    s.tf_lower = spec_.tf_lower;
    s.tf_upper = spec_.tf_upper;
    s.tf_scale = spec_.tf - spec_.t0;
  }
  const int n = static_cast<int>(spec_.variables.size());
  s.start.resize(n);
  s.lower.resize(n);
  s.upper.resize(n);
  s.scale.resize(n);
  for (int k = 0; k < n; ++k) {
    const VariableSpec& v = spec_.variables[k];
    s.names.push_back(v.name);
    s.start[k] = v.start;
    s.lower[k] = v.lower;
    s.upper[k] = v.upper;
    s.scale[k] = v.scale;
  }
  return s;
}

void FileProblemFamily::Build(const Eigen::VectorXd& p, double tf, ocp::Problem* problem,
                              std::vector<ocp::ProblemTangent>* tangents,
                              std::vector<ocp::TerminalConstraintTangent>* final_time) const {
  const std::vector<double> values(p.data(), p.data() + p.size());
  ParseOptions options;
  options.variable_values = &values;
  ProblemSpec spec = ParseProblemWith(tree_, file_, options);
  spec.tf = tf;
  auto model = std::make_shared<const dae::DescriptorModel>(BuildModel(spec));
  *problem = BuildProblem(spec, model);
  if (final_time) *final_time = FinalTimeConstraintTangents(spec);
  tangents->clear();
  for (const VariableSpec& v : spec.variables) {
    std::map<std::string, double> d;
    ParseOptions seeded = options;
    seeded.tangent_of = v.name;
    seeded.tangents = &d;
    ParseProblemWith(tree_, file_, seeded);
    tangents->push_back(BuildProblemTangent(spec, *problem, d, v.name));
  }
}

}  // namespace apps
