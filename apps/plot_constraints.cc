#include "apps/plot_constraints.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include <fmt/format.h>

#include "apps/expression.h"
#include "apps/expression_probe.h"
#include "apps/spec_node.h"

namespace apps {
namespace {

// The unit of a name an expression may use.
std::string NameUnit(const ProblemSpec& s, const std::string& name) {
  if (name == "t") return "s";
  for (const InputSpec& in : s.inputs)
    if (in.name == name) return in.kind == dae::InputKind::kTorque ? "N m" : "N";
  const size_t dot = name.rfind('.');
  if (dot == std::string::npos) return "";
  const std::string suffix = name.substr(dot + 1), owner = name.substr(0, dot);
  for (const JointSpec& j : s.joints) {
    if (j.name != owner) continue;
    if (j.type == JointType::kRevolute) return "N";                        // fx, fy
    if (j.type == JointType::kTranslational) return suffix == "m" ? "N m" : "N";
    return "";  // a linear constraint's multiplier: its unit depends on its terms
  }
  if (suffix == "x" || suffix == "y") return "m";
  if (suffix == "theta") return "rad";
  if (suffix == "vx" || suffix == "vy") return "m/s";
  if (suffix == "omega") return "rad/s";
  return "";
}

std::string BoundLabel(const char* what, double value, const std::string& unit) {
  return fmt::format("{} {}{}", what, FormatNumber(value), unit.empty() ? "" : " " + unit);
}

PlotSeries Level(const std::string& label, const std::vector<double>& t, double value) {
  PlotSeries s{label, {t.front(), t.back()}, {value, value}, true};
  s.colour = 3;  // red, the bounds' colour in every panel
  return s;
}

}  // namespace

std::string ConstraintUnit(const ProblemSpec& spec, const ConstraintSpec& c) {
  const ExpressionProbe probe(spec, true);
  std::vector<double> g;
  try {
    g = probe.Values(c.expression);
  } catch (const ExpressionError&) {
    return "";
  }
  auto unit_one = [&](const std::vector<double>& column) {
    const std::optional<AffineFit> fit = ExpressionProbe::Fit(g, column);
    return fit && std::fabs(std::fabs(fit->a) - 1.0) <= 1e-12;
  };
  for (const JointSpec& j : spec.joints)
    if (j.type == JointType::kRevolute && unit_one(probe.ForceNorm(j.name))) return "N";
  std::vector<std::string> names = spec.CoordinateNames();
  for (const std::vector<std::string>& more :
       {spec.VelocityNames(), MultiplierNames(spec), spec.InputNames()})
    names.insert(names.end(), more.begin(), more.end());
  names.push_back("t");
  for (const std::string& n : names)
    if (unit_one(probe.Column(n))) return NameUnit(spec, n);
  return "";
}

Figure ConstraintFigure(const ProblemSpec& spec, const std::vector<double>& t,
                        const ExtraColumns& columns, const std::string& title) {
  Figure f;
  f.title = title + ": constraints";
  f.x_label = AxisLabel("t", "s");
  for (const ConstraintSpec& c : spec.constraints) {
    const auto column = std::find_if(columns.begin(), columns.end(), [&](const auto& entry) {
      return entry.first == "constraint." + c.name;
    });
    if (column == columns.end()) continue;
    const std::string unit = ConstraintUnit(spec, c);
    Panel p;
    const std::vector<double>& g = column->second;
    p.title = fmt::format("{} ({}): {}{}", c.name, c.kind, c.expression,
                          g.empty() ? "" : fmt::format(" (at tf: {:.6g})", g.back()));
    p.y_label = unit.empty() ? c.name + " (its expression's unit)" : AxisLabel(c.name, unit);
    p.series.push_back({"g(t)", t, g, false});
    if (c.lower == c.upper) {
      p.series.push_back(Level(BoundLabel("equals", c.lower, unit), t, c.lower));
    } else {
      if (std::isfinite(c.lower)) p.series.push_back(Level(BoundLabel("lower", c.lower, unit), t, c.lower));
      if (std::isfinite(c.upper)) p.series.push_back(Level(BoundLabel("upper", c.upper, unit), t, c.upper));
    }
    f.panels.push_back(std::move(p));
  }
  f.grid_columns = f.panels.size() > 3 ? 2 : 1;
  return f;
}

std::string WriteConstraintPlot(const std::string& dir, const ProblemSpec& spec,
                                const std::vector<double>& t, const ExtraColumns& columns,
                                const std::string& title, ImageFormat format) {
  if (spec.constraints.empty() || t.empty()) return "";
  const std::string path = dir + "/constraints." + ImageExtension(format);
  WriteFigure(ConstraintFigure(spec, t, columns, title), path, format);
  return path;
}

}  // namespace apps
