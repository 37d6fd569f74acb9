#include "design/design_problem.h"

#include <cmath>

#include <fmt/format.h>

#include "common/input_error.h"

namespace design {

namespace {

// True when some datum of the mechanism has a non-zero derivative in the seeded direction.
bool DataDepend(const MechanismData<Dual>& m) {
  auto nz = [](const Dual& x) { return x.d != 0.0; };
  auto nz2 = [&](const Vec2<Dual>& x) { return nz(x.x()) || nz(x.y()); };
  for (const auto& b : m.bodies)
    if (nz(b.mass) || nz(b.inertia)) return true;
  for (const auto& j : m.joints)
    if (nz2(j.s_i) || nz2(j.s_j)) return true;
  for (const auto& d : m.drivers)
    if (nz(d.offset)) return true;
  for (const auto& p : m.points)
    if (nz2(p.s)) return true;
  return nz2(m.gravity);
}

// True when the functional's value depends on b_k directly (its partial at the first grid point
// with the data frozen).
bool FunctionalDepends(const Functional& f, const DesignEvaluation& e, int k) {
  Vector<Dual> b = e.b().cast<Dual>();
  b[k].d = 1.0;
  if (f.kind() == FunctionalKind::kDesign) return f.design_dual()(b).d != 0.0;
  const MechanismData<Dual> data = Promote(e.data());
  const GridState& s = e.analysis().points[0];
  const Vector<Dual> q = s.q.cast<Dual>(), v = s.v.cast<Dual>(), a = s.a.cast<Dual>(),
                     l = s.lambda.cast<Dual>();
  Vector<Dual> bk = e.b().cast<Dual>();
  bk[k].d = 1.0;
  const Dual h = f.point_dual()(PointArgs<Dual>{data, q, v, a, l, bk, s.alpha});
  if (h.d != 0.0) return true;
  if (f.kind() == FunctionalKind::kIntegral) return f.outer_dual()(Dual(h.v), bk).d != 0.0;
  return false;
}

}  // namespace

void DesignProblem::Check() const {
  const int n = num_variables();
  if (n != mechanism.num_design())
    throw common::InputError(id + ": design", "the mechanism takes " +
                                                  std::to_string(mechanism.num_design()) +
                                                  " design variables, the problem declares " +
                                                  std::to_string(n));
  if (lower.size() != n || upper.size() != n ||
      static_cast<int>(variable_names.size()) != n)
    throw common::InputError(id + ": design", "bounds and names must have one entry per variable");
  for (int k = 0; k < n; ++k) {
    const std::string where = id + ": design.variables." + variable_names[k];
    if (!std::isfinite(start[k])) throw common::InputError(where, "start must be finite");
    if (!(lower[k] <= upper[k])) throw common::InputError(where, "lower bound above upper bound");
    if (start[k] < lower[k] || start[k] > upper[k])
      throw common::InputError(where, fmt::format("start {:g} outside its bounds [{:g}, {:g}]",
                                                  start[k], lower[k], upper[k]));
  }
  if (cost.kind() == FunctionalKind::kGridPoint)
    throw common::InputError(id + ": cost '" + cost.name() + "'",
                             "a cost must be one number (an integral or a function of the design; "
                             "a min-max cost goes through a bound variable)");
  const DesignEvaluation e(mechanism, grid, start, analysis);
  for (int k = 0; k < n; ++k) {
    Vector<Dual> b = start.cast<Dual>();
    b[k].d = 1.0;
    bool used = DataDepend(mechanism.Build(b)) || FunctionalDepends(cost, e, k);
    for (size_t c = 0; !used && c < constraints.size(); ++c)
      used = FunctionalDepends(constraints[c].functional, e, k);
    if (!used)
      throw common::InputError(id + ": design.variables." + variable_names[k],
                               "nothing depends on this design variable");
  }
}

}  // namespace design
