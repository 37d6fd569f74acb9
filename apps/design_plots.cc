#include "apps/design_plots.h"

#include <cmath>
#include <limits>
#include <optional>

#include <fmt/format.h>

#include "design/design_evaluation.h"
#include "design/state_equations.h"

namespace apps {

namespace {

constexpr int kTracePoints = 241;
constexpr int kPoses = 5;
const double kNaN = std::numeric_limits<double>::quiet_NaN();

// The problem's input range on kTracePoints points (periodic: one period).
design::InputGrid TraceGrid(const design::InputGrid& g) {
  const double a0 = g.alphas.front(), a1 = a0 + g.range();
  design::InputGrid fine = design::InputGrid::Uniform(a0, a1, kTracePoints, g.periodic);
  fine.rates = g.rates;
  return fine;
}

// The design analysed on the trace grid from q0; on the problem's own grid when the finer one
// cannot be assembled (a design near a toggle).
design::DesignEvaluation Trace(const design::DesignProblem& p, const Eigen::VectorXd& b,
                               const Eigen::VectorXd& q0) {
  try {
    return design::DesignEvaluation(p.mechanism, TraceGrid(p.grid), b, p.analysis, q0);
  } catch (const design::AssemblyError&) {
    return design::DesignEvaluation(p.mechanism, p.grid, b, p.analysis, q0);
  }
}

Eigen::Vector2d WorldPoint(int body, const design::Vec2<double>& s, const design::GridState& x) {
  return design::MovePoint<double>(body, s, x.q, x.v, x.a).p;
}

// Each body as the polygon of its joints and points (a segment for a binary link), the ground
// pivots joined by a dashed line; body polygons separated by NaN (pen up).
void AddPose(const design::DesignEvaluation& e, int j, int colour, Panel* panel) {
  const auto& m = e.data();
  const design::GridState& x = e.analysis().points[j];
  PlotSeries links{fmt::format("alpha = {:.3g}", x.alpha), {}, {}, false, colour, true};
  for (int k = 0; k < static_cast<int>(m.bodies.size()); ++k) {
    std::vector<Eigen::Vector2d> corners;
    for (const auto& joint : m.joints) {
      if (joint.body_i == k) corners.push_back(WorldPoint(k, joint.s_i, x));
      if (joint.body_j == k) corners.push_back(WorldPoint(k, joint.s_j, x));
    }
    for (const auto& pt : m.points)
      if (pt.body == k) corners.push_back(WorldPoint(k, pt.s, x));
    if (corners.size() > 2) corners.push_back(corners.front());
    for (const auto& c : corners) links.x.push_back(c.x()), links.y.push_back(c.y());
    links.x.push_back(kNaN), links.y.push_back(kNaN);
  }
  panel->series.push_back(links);
}

void AddGround(const design::DesignEvaluation& e, Panel* panel) {
  PlotSeries ground{"ground", {}, {}, true, 7, false};
  for (const auto& joint : e.data().joints) {
    const design::Vec2<double>* s = joint.body_i == design::kGround   ? &joint.s_i
                                    : joint.body_j == design::kGround ? &joint.s_j
                                                                      : nullptr;
    if (s) ground.x.push_back(s->x()), ground.y.push_back(s->y());
  }
  if (ground.x.size() > 1) panel->series.push_back(ground);
}

PlotSeries PointPath(const design::DesignEvaluation& e, int point, const std::string& label,
                     bool dashed, int colour) {
  const auto& pt = e.data().points[point];
  PlotSeries s{label, {}, {}, dashed, colour, true};
  for (const design::GridState& x : e.analysis().points) {
    const Eigen::Vector2d w = WorldPoint(pt.body, pt.s, x);
    s.x.push_back(w.x()), s.y.push_back(w.y());
  }
  if (e.grid().periodic && !s.x.empty()) s.x.push_back(s.x.front()), s.y.push_back(s.y.front());
  return s;
}

std::string MechanismFigure(const std::string& dir, const design::DesignProblem& p,
                            const DesignFileExtras& extras, const design::DesignEvaluation& final_e,
                            const design::DesignEvaluation& start_e, ImageFormat format) {
  Figure f;
  f.title = p.id + ": the final design at five input values";
  f.x_label = AxisLabel("x", extras.si_units ? "m" : "");
  Panel panel;
  panel.y_label = AxisLabel("y", extras.si_units ? "m" : "");
  panel.equal_aspect = true;
  const int n = static_cast<int>(final_e.analysis().points.size());
  for (int i = 0; i < kPoses; ++i) {
    const int j = final_e.grid().periodic ? i * n / kPoses : i * (n - 1) / (kPoses - 1);
    AddPose(final_e, j, i, &panel);
  }
  AddGround(final_e, &panel);
  if (!extras.wanted_path.empty()) {
    PlotSeries wanted{"wanted path", {}, {}, true, 9, true};
    for (const auto& w : extras.wanted_path) wanted.x.push_back(w.x()), wanted.y.push_back(w.y());
    panel.series.push_back(wanted);
  }
  int colour = kPoses;
  for (int k = 0; k < static_cast<int>(final_e.data().points.size()); ++k, ++colour) {
    const std::string& name = final_e.data().points[k].name;
    panel.series.push_back(PointPath(final_e, k, name + " path, final design", false, colour));
    panel.series.push_back(PointPath(start_e, k, name + " path, start design", true, colour));
  }
  f.panels = {panel};
  const std::string path = dir + "/mechanism." + ImageExtension(format);
  WriteFigure(f, path, format, 1000, 760);
  return path;
}

std::vector<double> Alphas(const design::DesignEvaluation& e) {
  std::vector<double> a;
  for (const auto& x : e.analysis().points) a.push_back(x.alpha);
  return a;
}

std::vector<double> ToStd(const Eigen::VectorXd& v) { return {v.data(), v.data() + v.size()}; }

std::string ConstraintsFigure(const std::string& dir, const design::DesignProblem& p,
                              const DesignFileExtras& extras,
                              const design::DesignEvaluation& final_e, ImageFormat format) {
  Figure f;
  f.title = p.id + ": grid-point constraints at the final design (<= 0 holds)";
  f.x_label = AxisLabel("input alpha", extras.si_units ? "rad" : "");
  const std::vector<double> alphas = Alphas(final_e);
  for (const auto& c : p.constraints) {
    if (c.functional.kind() != design::FunctionalKind::kGridPoint) continue;
    Panel panel;
    panel.title = c.functional.name();
    panel.y_label = "value";
    panel.series.push_back({"final design", alphas, ToStd(final_e.PointValues(c.functional))});
    panel.series.push_back({"limit 0", {alphas.front(), alphas.back()}, {0.0, 0.0}, true, 7});
    f.panels.push_back(panel);
  }
  if (f.panels.empty()) return "";
  const std::string path = dir + "/constraints." + ImageExtension(format);
  WriteFigure(f, path, format);
  return path;
}

// Per grid point: each joint's |f|, the shaking force, each driver's torque.
std::vector<std::vector<double>> ForceTraces(const design::DesignEvaluation& e) {
  const auto& m = e.data();
  const size_t nj = m.joints.size(), nd = m.drivers.size();
  std::vector<std::vector<double>> traces(nj + 1 + nd);
  for (const design::GridState& x : e.analysis().points) {
    Eigen::Vector2d shaking = Eigen::Vector2d::Zero();
    for (size_t k = 0; k < nj; ++k) {
      const Eigen::Vector2d f = x.lambda.segment<2>(2 * k);  // of body j on body i
      traces[k].push_back(f.norm());
      if (m.joints[k].body_j == design::kGround) shaking -= f;
      if (m.joints[k].body_i == design::kGround) shaking += f;
    }
    traces[nj].push_back(shaking.norm());
    for (size_t d = 0; d < nd; ++d) traces[nj + 1 + d].push_back(x.lambda[2 * nj + d]);
  }
  return traces;
}

std::string ForcesFigure(const std::string& dir, const design::DesignProblem& p,
                         const DesignFileExtras& extras, const design::DesignEvaluation& final_e,
                         const design::DesignEvaluation& other_e, const std::string& other_label,
                         ImageFormat format) {
  Figure f;
  f.title = p.id + ": bearing forces, shaking force and input torque";
  f.x_label = AxisLabel("input alpha", extras.si_units ? "rad" : "");
  f.grid_columns = 2;
  const auto& m = final_e.data();
  const auto final_t = ForceTraces(final_e), other_t = ForceTraces(other_e);
  const std::vector<double> a = Alphas(final_e), b = Alphas(other_e);
  for (size_t k = 0; k < final_t.size(); ++k) {
    Panel panel;
    const bool torque = k > m.joints.size();
    panel.title = k < m.joints.size()    ? "bearing " + m.joints[k].name
                  : k == m.joints.size() ? "shaking force (ground bearings' resultant)"
                                         : "driver " + m.drivers[k - m.joints.size() - 1].name;
    panel.y_label = torque ? AxisLabel("torque", extras.si_units ? "N m" : "")
                           : AxisLabel("|force|", extras.si_units ? "N" : "");
    panel.series.push_back({"final design", a, final_t[k]});
    panel.series.push_back({other_label, b, other_t[k], true});
    f.panels.push_back(panel);
  }
  const std::string path = dir + "/forces." + ImageExtension(format);
  WriteFigure(f, path, format);
  return path;
}

}  // namespace

std::vector<std::string> WriteDesignPlots(const std::string& dir, const design::DesignProblem& p,
                                          const DesignFileExtras& extras,
                                          const Eigen::VectorXd& final_design,
                                          const Eigen::VectorXd& final_q0, ImageFormat format) {
  const design::DesignEvaluation final_e = Trace(p, final_design, final_q0);
  const design::DesignEvaluation start_e = Trace(p, p.start, Eigen::VectorXd());
  std::vector<std::string> written{MechanismFigure(dir, p, extras, final_e, start_e, format)};
  const std::string constraints = ConstraintsFigure(dir, p, extras, final_e, format);
  if (!constraints.empty()) written.push_back(constraints);
  const bool reference = extras.reference_design.size() > 0;
  std::optional<design::DesignEvaluation> reference_e;
  if (reference) reference_e.emplace(Trace(p, extras.reference_design, Eigen::VectorXd()));
  written.push_back(ForcesFigure(dir, p, extras, final_e, reference ? *reference_e : start_e,
                                 reference ? "reference design" : "start design", format));
  return written;
}

}  // namespace apps
