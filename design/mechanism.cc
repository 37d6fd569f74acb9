#include "design/mechanism.h"

#include <cmath>
#include <set>

#include "common/input_error.h"

namespace design {

MechanismData<Dual> Promote(const MechanismData<double>& m) {
  MechanismData<Dual> r;
  for (const auto& b : m.bodies) r.bodies.push_back({b.name, b.mass, b.inertia, b.guess});
  for (const auto& j : m.joints)
    r.joints.push_back({j.name, j.body_i, j.s_i.cast<Dual>(), j.body_j, j.s_j.cast<Dual>()});
  for (const auto& d : m.drivers)
    r.drivers.push_back({d.name, d.body_i, d.body_j, Dual(d.offset), d.rate});
  for (const auto& p : m.points) r.points.push_back({p.name, p.body, p.s.cast<Dual>()});
  r.gravity = m.gravity.cast<Dual>();
  return r;
}

MechanismData<double> MechanismDefinition::Build(const Eigen::VectorXd& b) const {
  MechanismData<double> data = build_double_(b);
  CheckMechanism(data);
  return data;
}

namespace {

void CheckBody(const MechanismData<double>& m, int body, const std::string& where) {
  if (body != kGround && (body < 0 || body >= static_cast<int>(m.bodies.size())))
    throw common::InputError(where, "body index " + std::to_string(body) + " out of range");
}

}  // namespace

void CheckMechanism(const MechanismData<double>& m) {
  // Bodies and constraints (joints, drivers: they name the multipliers) have separate names.
  std::set<std::string> body_names, names;
  for (const auto& b : m.bodies) {
    const std::string where = "body '" + b.name + "'";
    if (!body_names.insert(b.name).second) throw common::InputError(where, "name used twice");
    if (!(b.mass > 0.0) || !std::isfinite(b.mass))
      throw common::InputError(where, "mass must be positive and finite");
    if (!(b.inertia > 0.0) || !std::isfinite(b.inertia))
      throw common::InputError(where, "inertia must be positive and finite");
  }
  for (const auto& j : m.joints) {
    const std::string where = "joint '" + j.name + "'";
    if (!names.insert(j.name).second) throw common::InputError(where, "name used twice");
    CheckBody(m, j.body_i, where);
    CheckBody(m, j.body_j, where);
    if (j.body_i == j.body_j) throw common::InputError(where, "joins a body to itself");
    if (!j.s_i.allFinite() || !j.s_j.allFinite())
      throw common::InputError(where, "joint points must be finite");
  }
  for (const auto& d : m.drivers) {
    const std::string where = "driver '" + d.name + "'";
    if (!names.insert(d.name).second) throw common::InputError(where, "name used twice");
    CheckBody(m, d.body_i, where);
    CheckBody(m, d.body_j, where);
    if (d.body_i == d.body_j) throw common::InputError(where, "drives a body against itself");
    if (!std::isfinite(d.offset)) throw common::InputError(where, "offset must be finite");
  }
  for (const auto& p : m.points) CheckBody(m, p.body, "point '" + p.name + "'");
  if (m.drivers.empty()) throw common::InputError("drivers", "a driven mechanism needs a driver");
  const int dof = m.nq() - m.nlambda();
  if (dof > 0)
    throw common::InputError("drivers", "the driving constraints leave " + std::to_string(dof) +
                                            " degree(s) of freedom (add drivers)");
  if (dof < 0)
    throw common::InputError("drivers", "the mechanism is over-constrained by " +
                                            std::to_string(-dof) + " equation(s)");
}

}  // namespace design
