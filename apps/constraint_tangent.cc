#include "apps/constraint_tangent.h"

#include <memory>

#include "design/dual.h"

namespace apps {
namespace {

// d g at (q, v) with the t slot's derivative dt and the constants' dc, the state's zero.
ocp::TerminalConstraintTangent Seeded(const ConstraintSpec& c, double tf, double dt,
                                      std::vector<double> dc) {
  ocp::TerminalConstraintTangent out;
  bool moves = dt != 0.0;
  for (double d : dc) moves = moves || d != 0.0;
  if (!moves) return out;
  out.g = [code = c.code, constants = c.constants, dc = std::move(dc), tf, dt](
              const Eigen::VectorXd& q, const Eigen::VectorXd& v) {
    const int nq = static_cast<int>(q.size()), n = 2 * nq;
    std::vector<design::Dual> slots(n + 1 + constants.size());
    for (int k = 0; k < nq; ++k) {
      slots[k] = q[k];
      slots[nq + k] = v[k];
    }
    slots[n] = design::Dual(tf, dt);
    for (size_t i = 0; i < constants.size(); ++i)
      slots[n + 1 + i] = design::Dual(constants[i], dc[i]);
    return code->Evaluate(slots.data()).d;
  };
  return out;
}

}  // namespace

std::vector<ocp::TerminalConstraintTangent> ConstraintTangents(
    const ProblemSpec& spec, const std::function<double(const std::string&)>& tangent,
    const std::string& variable) {
  std::vector<ocp::TerminalConstraintTangent> out;
  for (const ConstraintSpec& c : spec.constraints) {
    if (c.kind != "terminal") continue;
    std::vector<double> dc;
    for (const std::string& name : c.constant_names)
      dc.push_back(name == variable ? 1.0 : tangent("parameters." + name));
    ocp::TerminalConstraintTangent t = Seeded(c, spec.tf, 0.0, dc);
    const double equals = tangent(c.path + ".equals");  // 0 where the file has none
    t.lower = equals + tangent(c.path + ".lower");
    t.upper = equals + tangent(c.path + ".upper");
    out.push_back(t);
  }
  return out;
}

std::vector<ocp::TerminalConstraintTangent> FinalTimeConstraintTangents(const ProblemSpec& spec) {
  std::vector<ocp::TerminalConstraintTangent> out;
  for (const ConstraintSpec& c : spec.constraints)
    if (c.kind == "terminal") out.push_back(Seeded(c, spec.tf, 1.0, std::vector<double>(c.constants.size(), 0.0)));
  return out;
}

}  // namespace apps
