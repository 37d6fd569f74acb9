// The constraints section of a problem file (apps/PROBLEM_FORMAT.md "constraints"): name ->
// {terminal: <expression of the final state>, equals: v | lower: a, upper: b} or
// {path: <expression of the motion>, upper/lower/equals, grid: N (, aggregate: ks, rho: R,
// windows: K)} or
// {integral: <expression of the motion>, upper/lower/equals}. A terminal expression is
// compiled once over the state names (coordinates, velocities), t and the parameters it uses; a
// path expression also over multipliers (J.fx ...) and inputs; the bounds are expressions of
// the parameters; an integral's integrand like a path expression without t. Read after the solver section: a problem with
// constraints needs a constrained method (ipopt, the default here, or gradient_projection).
#include <cmath>
#include <string>
#include <vector>

#include "apps/section_readers.h"
#include "apps/suggest.h"

namespace apps {
namespace {

// What the expression of a terminal constraint may not use, with the reason.
std::string ForbiddenName(const ProblemSpec& spec, const std::string& name) {
  for (const std::string& u : spec.InputNames())
    if (u == name) return "the input '" + name + "'";
  const size_t dot = name.find('.');
  if (dot != std::string::npos)
    for (const std::string& j : spec.JointNames())
      if (name.compare(0, dot, j) == 0 && dot == j.size())
        return "the multiplier '" + name + "' of joint '" + j + "'";
  return "";
}

void Compile(const ProblemFileTop& top, const ProblemSpec& spec, const SpecNode& where,
             ConstraintSpec* c) {
  std::vector<std::string> state = spec.CoordinateNames();
  for (const std::string& v : spec.VelocityNames()) state.push_back(v);
  const int nstate = static_cast<int>(state.size());
  std::vector<std::string> constant_names;
  std::string forbidden;
  auto slot = [&](const std::string& name) -> int {
    for (int k = 0; k < nstate; ++k)
      if (state[k] == name) return k;
    if (name == "t") return nstate;
    for (size_t i = 0; i < constant_names.size(); ++i)
      if (constant_names[i] == name) return nstate + 1 + static_cast<int>(i);
    double value = 0.0;
    if (top.scope() && top.scope()->resolve(name, &value)) {
      constant_names.push_back(name);
      c->constants.push_back(value);
      c->constant_names.push_back(name);
      return nstate + static_cast<int>(constant_names.size());
    }
    if (forbidden.empty()) forbidden = ForbiddenName(spec, name);
    return -1;
  };
  auto names = [&] {
    std::vector<std::string> all = state;
    all.push_back("t");
    if (top.scope()) for (const std::string& p : top.scope()->names()) all.push_back(p);
    return all;
  };
  try {
    c->code = std::make_shared<const CompiledExpression>(c->expression, slot, names, true);
  } catch (const ExpressionError& e) {
    if (!forbidden.empty())
      where.Fail("'" + c->expression + "' uses " + forbidden +
                 ": a terminal constraint is a function of the final coordinates, velocities, "
                 "t and the parameters");
    where.Fail("'" + c->expression + "': " + e.what() + " (at character " +
               std::to_string(e.position()) + ")");
  }
}

// A path expression: slots for the names it uses, in order of first use (ConstraintSpec), the
// parameters by value after them. Multiplier names are checked against the model later.
void CompilePath(const ProblemFileTop& top, const ProblemSpec& spec, const SpecNode& where,
                 ConstraintSpec* c) {
  std::vector<std::string> known = spec.CoordinateNames();
  for (const std::string& v : spec.VelocityNames()) known.push_back(v);
  for (const std::string& u : spec.InputNames()) known.push_back(u);
  known.push_back("t");
  auto is_multiplier = [&](const std::string& name) {
    const size_t dot = name.find('.');
    if (dot == std::string::npos) return false;
    for (const std::string& j : spec.JointNames())
      if (name.compare(0, dot, j) == 0 && dot == j.size()) return true;
    return false;
  };
  std::vector<std::string> constant_names;
  std::vector<double> constant_values;
  // Variables first (slots 0 ..), constants numbered from 1000000 and renumbered after.
  constexpr int kConstantBase = 1000000;
  auto slot = [&](const std::string& name) -> int {
    for (size_t k = 0; k < c->slot_names.size(); ++k)
      if (c->slot_names[k] == name) return static_cast<int>(k);
    for (size_t k = 0; k < constant_names.size(); ++k)
      if (constant_names[k] == name) return kConstantBase + static_cast<int>(k);
    bool variable = is_multiplier(name);
    for (const std::string& k : known) variable = variable || k == name;
    if (variable) {
      c->slot_names.push_back(name);
      return static_cast<int>(c->slot_names.size()) - 1;
    }
    double value = 0.0;
    if (top.scope() && top.scope()->resolve(name, &value)) {
      constant_names.push_back(name);
      constant_values.push_back(value);
      return kConstantBase + static_cast<int>(constant_names.size()) - 1;
    }
    return -1;
  };
  auto names = [&] {
    std::vector<std::string> all = known;
    if (top.scope()) for (const std::string& p : top.scope()->names()) all.push_back(p);
    return all;
  };
  // Two passes: the first finds the names (slot numbers of constants provisional), the
  // second compiles with the constants after the variables.
  try {
    CompiledExpression(c->expression, slot, names, true);
  } catch (const ExpressionError& e) {
    where.Fail("'" + c->expression + "': " + e.what() + " (at character " +
               std::to_string(e.position()) + ")");
  }
  const int nvar = static_cast<int>(c->slot_names.size());
  auto final_slot = [&](const std::string& name) -> int {
    const int k = slot(name);
    return k >= kConstantBase ? nvar + (k - kConstantBase) : k;
  };
  c->constants = constant_values;
  c->constant_names = constant_names;
  c->code = std::make_shared<const CompiledExpression>(c->expression, final_slot, names, true);
}

// A path constraint's {aggregate: ks, rho: R, windows: K} (PROBLEM_FORMAT.md): rho > 0 in
// units of 1 / the expression, windows between 1 and the grid's points (checked with the grid
// by ocp::ValidateConstraints).
void ReadAggregate(const SpecNode& node, ConstraintSpec* c) {
  if (!node.Has("aggregate")) {
    for (const char* key : {"rho", "windows"})
      if (node.Has(key))
        node.Get(key).Fail(std::string("'") + key + "' belongs to 'aggregate: ks'");
    return;
  }
  const SpecNode a = node.Get("aggregate");
  if (a.String() != "ks") a.Fail("unknown aggregate '" + a.String() + "': the one known is ks");
  if (!node.Has("rho")) a.Fail("'aggregate: ks' needs 'rho: <number > 0>'");
  if (node.Has("equals")) a.Fail("an equality cannot be aggregated (KS bounds one side)");
  const SpecNode rho = node.Get("rho");
  c->aggregate_rho = rho.Number();
  if (!(c->aggregate_rho > 0.0) || !std::isfinite(c->aggregate_rho))
    rho.Fail("expected a finite rho > 0, got " + FormatNumber(c->aggregate_rho));
  if (node.Has("windows")) {
    const SpecNode w = node.Get("windows");
    const double n = w.Number();
    const int points = (c->grid > 0 ? c->grid : 0) + 1;
    if (!(n >= 1) || n != std::floor(n) || (c->grid > 0 && n > points))
      w.Fail("expected a whole number of windows between 1 and the grid's points, got " +
             FormatNumber(n));
    c->windows = static_cast<int>(n);
  }
}

ConstraintSpec ReadConstraint(const ProblemFileTop& top, const ProblemSpec& spec,
                              const std::string& name, const SpecNode& node) {
  CheckName(node, name, "constraint");
  if (!node.IsMap())
    node.Fail("expected a constraint ({terminal: <expression>, equals: <value>} or lower/upper), "
              "got " + node.Describe());
  node.ExpectMap({"terminal", "path", "integral", "equals", "lower", "upper", "grid",
                  "aggregate", "rho", "windows"});
  const int kinds = int(node.Has("terminal")) + int(node.Has("path")) + int(node.Has("integral"));
  if (kinds == 0)
    node.Fail("missing 'terminal: <expression of the final state>', 'path: <expression>' or "
              "'integral: <expression>'");
  if (kinds > 1) node.Fail("give one of 'terminal', 'path' and 'integral'");
  ConstraintSpec c;
  c.name = name;
  c.path = node.path();
  if (node.Has("terminal")) {
    for (const char* key : {"grid", "aggregate", "rho", "windows"})
      if (node.Has(key))
        node.Get(key).Fail(std::string("'") + key + "' belongs to path constraints");
    const SpecNode expr = node.Get("terminal");
    c.expression = expr.String();
    Compile(top, spec, expr, &c);
  } else if (node.Has("integral")) {
    c.kind = "integral";
    const SpecNode expr = node.Get("integral");
    for (const char* key : {"grid", "aggregate", "rho", "windows"})
      if (node.Has(key))
        node.Get(key).Fail(std::string("'") + key + "' belongs to path constraints");
    c.expression = expr.String();
    CompilePath(top, spec, expr, &c);
    for (const std::string& n : c.slot_names)
      if (n == "t")
        expr.Fail("'" + c.expression + "' uses t: an integrand is a function of the "
                  "coordinates, velocities, multipliers, inputs and parameters");
  } else {
    c.kind = "path";
    const SpecNode expr = node.Get("path");
    c.expression = expr.String();
    CompilePath(top, spec, expr, &c);
    if (node.Has("grid")) {
      const SpecNode g = node.Get("grid");
      const double n = g.Number();
      if (!(n >= 1) || n != std::floor(n) || n > 1e6)
        g.Fail("expected a whole number of grid intervals >= 1, got " + FormatNumber(n));
      c.grid = static_cast<int>(n);
    }
    ReadAggregate(node, &c);
    if (c.aggregate_rho > 0.0 && (spec.free_final_time || !spec.variables.empty()))
      node.Get("aggregate").Fail("KS aggregates are not implemented together with a free final "
                                 "time or design variables: leave 'aggregate' out (one row per "
                                 "grid point)");
  }
  if (node.Has("equals")) {
    for (const char* key : {"lower", "upper"})
      if (node.Has(key))
        node.Get(key).Fail(std::string("'") + key + "' together with 'equals': give one or the other");
    c.lower = c.upper = node.Get("equals").Number();
  } else {
    if (!node.Has("lower") && !node.Has("upper"))
      node.Fail("no bound: give 'equals', or 'lower' and/or 'upper'");
    if (node.Has("lower")) c.lower = node.Get("lower").Number();
    if (node.Has("upper")) c.upper = node.Get("upper").Number();
    if (c.lower > c.upper)
      node.Fail("lower " + FormatNumber(c.lower) + " above upper " + FormatNumber(c.upper) +
                " (contradictory bounds)");
  }
  return c;
}

}  // namespace

void ReadConstraintSection(const ProblemFileTop& top, ProblemSpec* spec) {
  if (!top.Has("constraints")) return;
  const SpecNode node = top.At("constraints");
  if (!node.IsMap())
    node.Fail("expected a map of constraints (name -> {terminal: ..., equals: ...}), got " +
              node.Describe());
  for (const auto& [name, item] : node.Entries())
    spec->constraints.push_back(ReadConstraint(top, *spec, name, item));
  if (spec->constraints.empty()) return;
  const ocp::Method method = spec->solver.options.method;
  const bool given = top.Has("solver") && top.At("solver").Has("method");
  if (!given) {
    spec->solver.options.method = ocp::Method::kIpopt;
  } else if (!ocp::IsConstrainedMethod(method)) {
    top.At("solver").Get("method").Fail(
        std::string("method ") + ocp::MethodName(method) +
        " cannot impose the file's constraints: use ipopt or gradient_projection");
  }
}

}  // namespace apps
