#include "apps/plot.h"

#include <cairo-pdf.h>
#include <cairo-svg.h>
#include <cairo.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "apps/outputs.h"
#include "apps/suggest.h"
#include "common/input_error.h"

namespace apps {
namespace {

// Tableau 10: distinguishable, and readable on white.
const double kPalette[10][3] = {{0.122, 0.467, 0.706}, {1.000, 0.498, 0.055}, {0.173, 0.627, 0.173},
                                {0.839, 0.153, 0.157}, {0.580, 0.404, 0.741}, {0.549, 0.337, 0.294},
                                {0.890, 0.467, 0.761}, {0.498, 0.498, 0.498}, {0.737, 0.741, 0.133},
                                {0.090, 0.745, 0.812}};
constexpr size_t kMaxLegendEntries = 12;
constexpr double kTitleBand = 40;                       // above the panels
constexpr int kSingleWidth = 900, kSingleHeight = 540;  // a figure of one panel
constexpr int kCellWidth = 640, kCellHeight = 300;      // a panel among several

struct Range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void Add(double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
};

struct Rect {
  double x, y, w, h;
};

cairo_status_t AppendToString(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

std::string TickLabel(double value, double step) {
  if (std::fabs(value) < 1e-12 * std::max(1.0, step)) return "0";
  const double a = std::fabs(value);
  if (a >= 1e5 || a < 1e-3) return fmt::format("{:.2g}", value);
  const int decimals = std::max(0, static_cast<int>(std::ceil(-std::log10(step) - 1e-9)));
  return fmt::format("{:.{}f}", value, decimals);
}

void TextAt(cairo_t* cr, const std::string& text, double x, double y, double align_x,
            double align_y) {
  cairo_text_extents_t e;
  cairo_text_extents(cr, text.c_str(), &e);
  cairo_move_to(cr, x - align_x * e.width - e.x_bearing, y - align_y * e.height - e.y_bearing);
  cairo_show_text(cr, text.c_str());
}

double TextWidth(cairo_t* cr, const std::string& text) {
  cairo_text_extents_t e;
  cairo_text_extents(cr, text.c_str(), &e);
  return e.width;
}

const double* Colour(int k) { return kPalette[((k % 10) + 10) % 10]; }

// Padded data range; a flat series gets a band so that it is visible.
Range Padded(Range r, bool is_y) {
  if (!std::isfinite(r.lo)) return {0, 1};
  if (!is_y) {
    if (r.hi <= r.lo) r.hi = r.lo + 1;
    return r;
  }
  if (r.hi - r.lo <= 1e-12 * std::max(1.0, std::fabs(r.lo))) {
    const double pad = std::max(1.0, std::fabs(r.lo)) * 0.5;
    return {r.lo - pad, r.hi + pad};
  }
  const double pad = 0.05 * (r.hi - r.lo);
  return {r.lo - pad, r.hi + pad};
}

Range DataRange(const std::vector<PlotSeries>& series, bool y) {
  Range r;
  for (const PlotSeries& s : series) {
    for (size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (std::isfinite(s.x[i]) && std::isfinite(s.y[i])) r.Add(y ? s.y[i] : s.x[i]);
    }
  }
  return r;
}

const double* Colour(int k);

const double* SeriesColour(const Panel& panel, size_t k) {
  const int c = panel.series[k].colour;
  return Colour(c >= 0 ? c : panel.first_colour + static_cast<int>(k));
}

// The series with a legend entry, in order.
std::vector<size_t> LegendSeries(const Panel& panel) {
  std::vector<size_t> shown;
  for (size_t k = 0; k < panel.series.size(); ++k)
    if (panel.series[k].in_legend) shown.push_back(k);
  return shown;
}

// The legend entries: the labels of the series shown in the legend, the overflow summarised.
std::vector<std::string> LegendLabels(const Panel& panel) {
  const std::vector<size_t> shown = LegendSeries(panel);
  std::vector<std::string> labels;
  bool any = false;
  for (size_t k = 0; k < shown.size() && k < kMaxLegendEntries; ++k) {
    labels.push_back(panel.series[shown[k]].label);
    any = any || !panel.series[shown[k]].label.empty();
  }
  if (!any) return {};
  if (shown.size() > kMaxLegendEntries) {
    labels.push_back(fmt::format("... and {} more", shown.size() - kMaxLegendEntries));
  }
  return labels;
}

void DrawAxes(cairo_t* cr, const Rect& a, const Range& x, const Range& y, bool x_labels) {
  const std::vector<double> xt = NiceTicks(x.lo, x.hi), yt = NiceTicks(y.lo, y.hi);
  const double xstep = xt.size() > 1 ? xt[1] - xt[0] : 1.0;
  const double ystep = yt.size() > 1 ? yt[1] - yt[0] : 1.0;
  auto px = [&](double v) { return a.x + (v - x.lo) / (x.hi - x.lo) * a.w; };
  auto py = [&](double v) { return a.y + a.h - (v - y.lo) / (y.hi - y.lo) * a.h; };
  cairo_set_line_width(cr, 1);
  cairo_set_font_size(cr, 13);
  for (double t : xt) {
    cairo_set_source_rgb(cr, 0.9, 0.9, 0.9);
    cairo_move_to(cr, std::round(px(t)) + 0.5, a.y);
    cairo_line_to(cr, std::round(px(t)) + 0.5, a.y + a.h);
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
    if (x_labels) TextAt(cr, TickLabel(t, xstep), px(t), a.y + a.h + 8, 0.5, 0.0);
  }
  for (double t : yt) {
    cairo_set_source_rgb(cr, 0.9, 0.9, 0.9);
    cairo_move_to(cr, a.x, std::round(py(t)) + 0.5);
    cairo_line_to(cr, a.x + a.w, std::round(py(t)) + 0.5);
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
    TextAt(cr, TickLabel(t, ystep), a.x - 8, py(t), 1.0, 0.5);
  }
  cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
  cairo_rectangle(cr, a.x + 0.5, a.y + 0.5, a.w, a.h);
  cairo_stroke(cr);
}

void DrawSeries(cairo_t* cr, const Panel& panel, const Rect& a, const Range& x, const Range& y) {
  auto px = [&](double v) { return a.x + (v - x.lo) / (x.hi - x.lo) * a.w; };
  auto py = [&](double v) { return a.y + a.h - (v - y.lo) / (y.hi - y.lo) * a.h; };
  cairo_save(cr);
  cairo_rectangle(cr, a.x, a.y, a.w, a.h);
  cairo_clip(cr);
  cairo_set_line_width(cr, 2);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  for (size_t k = 0; k < panel.series.size(); ++k) {
    const PlotSeries& s = panel.series[k];
    const double* c = SeriesColour(panel, k);
    cairo_set_source_rgb(cr, c[0], c[1], c[2]);
    const double dash[] = {8.0, 5.0};
    cairo_set_dash(cr, dash, s.dashed ? 2 : 0, 0);
    bool pen_down = false;
    for (size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) {
        pen_down = false;
        continue;
      }
      if (pen_down) {
        cairo_line_to(cr, px(s.x[i]), py(s.y[i]));
      } else {
        cairo_move_to(cr, px(s.x[i]), py(s.y[i]));
        pen_down = true;
      }
    }
    cairo_stroke(cr);
  }
  cairo_restore(cr);
}

// The legend to the right of the axes, its top aligned with theirs.
void DrawLegend(cairo_t* cr, const Panel& panel, const std::vector<std::string>& labels, double x,
                double top) {
  cairo_set_font_size(cr, 12);
  const double row = 17;
  const std::vector<size_t> shown = LegendSeries(panel);
  for (size_t k = 0; k < labels.size(); ++k) {
    const double y = top + 4 + row * (k + 0.5);
    if (k < shown.size() && k < kMaxLegendEntries) {
      const double* c = SeriesColour(panel, shown[k]);
      cairo_set_source_rgb(cr, c[0], c[1], c[2]);
      const double dash[] = {6.0, 3.0};
      cairo_set_dash(cr, dash, panel.series[shown[k]].dashed ? 2 : 0, 0);
      cairo_set_line_width(cr, 2);
      cairo_move_to(cr, x, y);
      cairo_line_to(cr, x + 26, y);
      cairo_stroke(cr);
      cairo_set_dash(cr, nullptr, 0, 0);
    }
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
    TextAt(cr, labels[k], x + 34, y, 0.0, 0.5);
  }
}

// Widths of a panel's y tick labels and of its legend (0 without one).
struct Margins {
  double ticks = 0, legend = 0;
};

Margins MarginsOf(cairo_t* cr, const Panel& panel, const Range& y, double cell_width) {
  Margins m;
  cairo_set_font_size(cr, 13);
  const std::vector<double> yt = NiceTicks(y.lo, y.hi);
  const double ystep = yt.size() > 1 ? yt[1] - yt[0] : 1.0;
  for (double t : yt) m.ticks = std::max(m.ticks, TextWidth(cr, TickLabel(t, ystep)));
  const std::vector<std::string> labels = LegendLabels(panel);
  cairo_set_font_size(cr, 12);
  for (const std::string& l : labels) m.legend = std::max(m.legend, TextWidth(cr, l));
  if (!labels.empty()) m.legend = std::min(m.legend + 56, 0.45 * cell_width);
  return m;
}

// One panel in its cell: title, axes with the y label, the series, the legend on the right.
// The margins are those of its grid column, so that stacked panels' axes line up.
// Widens the shorter of x and y about its centre so that one unit has the same length on both
// axes of `a`, with a margin of 4% of the larger span.
void EqualAspect(const Rect& a, Range* x, Range* y) {
  const double pad = 0.04 * std::max(x->hi - x->lo, y->hi - y->lo);
  *x = {x->lo - pad, x->hi + pad};
  *y = {y->lo - pad, y->hi + pad};
  const double ux = (x->hi - x->lo) / a.w, uy = (y->hi - y->lo) / a.h;
  Range* narrow = ux < uy ? x : y;
  const double half = 0.5 * std::max(ux, uy) * (ux < uy ? a.w : a.h);
  const double centre = 0.5 * (narrow->lo + narrow->hi);
  *narrow = {centre - half, centre + half};
}

void DrawPanel(cairo_t* cr, const Panel& panel, const Rect& cell, Range x, Range y,
               const Margins& margins, const std::string& x_label, bool bottom_row) {
  const std::vector<std::string> labels = LegendLabels(panel);
  const double tick_width = margins.ticks, legend_width = margins.legend;
  const double left = cell.x + 40 + tick_width, right = cell.x + cell.w - 14 - legend_width;
  const double top = cell.y + (panel.title.empty() ? 12 : 30);
  const double bottom = cell.y + cell.h - (bottom_row ? 54 : 28);
  const Rect axes{left, top, std::max(10.0, right - left), std::max(10.0, bottom - top)};
  if (panel.equal_aspect) EqualAspect(axes, &x, &y);

  DrawAxes(cr, axes, x, y, true);
  cairo_set_font_size(cr, 13);
  cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
  if (bottom_row) TextAt(cr, x_label, axes.x + 0.5 * axes.w, cell.y + cell.h - 10, 0.5, 1.0);
  cairo_save(cr);
  cairo_translate(cr, cell.x + 14, axes.y + 0.5 * axes.h);
  cairo_rotate(cr, -M_PI / 2);
  TextAt(cr, panel.y_label, 0, 0, 0.5, 0.5);
  cairo_restore(cr);
  if (!panel.title.empty()) {
    cairo_set_font_size(cr, 14);
    TextAt(cr, panel.title, axes.x + 0.5 * axes.w, cell.y + 8, 0.5, 0.0);
  }
  DrawSeries(cr, panel, axes, x, y);
  if (!labels.empty()) DrawLegend(cr, panel, labels, axes.x + axes.w + 12, axes.y);
}

std::vector<Panel> PanelsOf(const Figure& f) {
  if (!f.panels.empty()) return f.panels;
  Panel p;
  p.y_label = f.y_label;
  p.series = f.series;
  return {p};
}

void Draw(cairo_t* cr, const Figure& f, const std::vector<Panel>& panels, double width,
          double height) {
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  const int n = static_cast<int>(panels.size());
  const int columns = std::max(1, std::min(f.grid_columns, n));
  const int rows = (n + columns - 1) / columns;
  // The x range of every panel; y per panel or per y_group.
  Range x;
  std::map<int, Range> group_y;
  for (const Panel& p : panels) {
    const Range px = DataRange(p.series, false), py = DataRange(p.series, true);
    x.Add(px.lo), x.Add(px.hi);
    if (p.y_group >= 0) group_y[p.y_group].Add(py.lo), group_y[p.y_group].Add(py.hi);
  }
  x = Padded(x, false);
  const double cell_w = width / columns, cell_h = (height - kTitleBand) / rows;
  std::vector<Range> ys;
  std::vector<Margins> column_margins(columns);
  for (int k = 0; k < n; ++k) {
    const Panel& p = panels[k];
    ys.push_back(Padded(p.y_group >= 0 ? group_y[p.y_group] : DataRange(p.series, true), true));
    const Margins m = MarginsOf(cr, p, ys.back(), cell_w);
    Margins& c = column_margins[k % columns];
    c.ticks = std::max(c.ticks, m.ticks);
    c.legend = std::max(c.legend, m.legend);
  }
  for (int k = 0; k < n; ++k) {
    const Rect cell{(k % columns) * cell_w, kTitleBand + (k / columns) * cell_h, cell_w, cell_h};
    DrawPanel(cr, panels[k], cell, x, ys[k], column_margins[k % columns], f.x_label,
              k + columns >= n);
  }
  cairo_set_font_size(cr, 16);
  cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
  TextAt(cr, f.title, 0.5 * width, 12, 0.5, 0.0);
}

// Renders onto the format's surface; the file's bytes.
std::string Render(const Figure& f, const std::vector<Panel>& panels, ImageFormat format, int width,
                   int height, const std::string& path) {
  std::string bytes;
  cairo_surface_t* surface = nullptr;
  switch (format) {
    case ImageFormat::kPng:
      surface = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, width, height);
      break;
    case ImageFormat::kPdf:
      surface = cairo_pdf_surface_create_for_stream(AppendToString, &bytes, width, height);
      break;
    case ImageFormat::kSvg:
      surface = cairo_svg_surface_create_for_stream(AppendToString, &bytes, width, height);
      break;
  }
  cairo_t* cr = cairo_create(surface);
  Draw(cr, f, panels, width, height);
  cairo_status_t status = cairo_status(cr);
  cairo_destroy(cr);
  if (status == CAIRO_STATUS_SUCCESS && format == ImageFormat::kPng) {
    status = cairo_surface_write_to_png_stream(surface, AppendToString, &bytes);
  }
  cairo_surface_finish(surface);  // PDF and SVG: flushes the document into `bytes`
  if (status == CAIRO_STATUS_SUCCESS) status = cairo_surface_status(surface);
  cairo_surface_destroy(surface);
  if (status != CAIRO_STATUS_SUCCESS) {
    throw common::InputError(
        path, std::string("cannot render the figure: ") + cairo_status_to_string(status));
  }
  return bytes;
}

}  // namespace

ImageFormat ParseImageFormat(const std::string& name) {
  if (name == "png") return ImageFormat::kPng;
  if (name == "pdf") return ImageFormat::kPdf;
  if (name == "svg") return ImageFormat::kSvg;
  throw common::InputError("--format", "unknown format '" + name + "'" +
                                           DidYouMean(name, {"png", "pdf", "svg"}) +
                                           "; known: png, pdf, svg");
}

std::string ImageExtension(ImageFormat format) {
  switch (format) {
    case ImageFormat::kPdf:
      return "pdf";
    case ImageFormat::kSvg:
      return "svg";
    case ImageFormat::kPng:
      break;
  }
  return "png";
}

std::vector<double> NiceTicks(double lo, double hi, int target) {
  if (!(hi > lo)) return {lo};
  const double raw = (hi - lo) / std::max(1, target);
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  double step = magnitude;
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    step = m * magnitude;
    if (step >= raw) break;
  }
  std::vector<double> ticks;
  for (double t = std::ceil(lo / step - 1e-9) * step; t <= hi + 1e-9 * step; t += step) {
    ticks.push_back(std::fabs(t) < 1e-12 * step ? 0.0 : t);
  }
  return ticks;
}

void WriteFigure(const Figure& figure, const std::string& path, ImageFormat format, int width,
                 int height) {
  const std::vector<Panel> panels = PanelsOf(figure);
  const int n = static_cast<int>(panels.size());
  const int columns = std::max(1, std::min(figure.grid_columns, n));
  const int rows = (n + columns - 1) / columns;
  if (width <= 0)
    width = n == 1 ? kSingleWidth : columns * (columns == 1 ? kSingleWidth : kCellWidth);
  if (height <= 0)
    height = n == 1 ? kSingleHeight : static_cast<int>(kTitleBand) + rows * kCellHeight;
  WriteFileAtomically(path, Render(figure, panels, format, width, height, path));
}

void WritePng(const Figure& figure, const std::string& path, int width, int height) {
  WriteFigure(figure, path, ImageFormat::kPng, width, height);
}

std::string AxisLabel(const std::string& quantity, const std::string& unit) {
  return unit.empty() ? quantity : quantity + " [" + unit + "]";
}

std::vector<ColumnKind> TrajectoryColumnKinds(const dae::DescriptorModel& model) {
  std::vector<ColumnKind> kinds{{"time", "s"}};
  for (int j = 0; j < model.nu(); ++j) {
    const bool torque = model.input(j).kind == dae::InputKind::kTorque;
    kinds.push_back(torque ? ColumnKind{"torque", "N m"} : ColumnKind{"force", "N"});
  }
  for (int i = 0; i < model.nq(); ++i) {
    kinds.push_back(i % 3 == 2 ? ColumnKind{"angle", "rad"} : ColumnKind{"position", "m"});
  }
  for (int i = 0; i < model.nv(); ++i) {
    kinds.push_back(i % 3 == 2 ? ColumnKind{"angular velocity", "rad/s"}
                               : ColumnKind{"velocity", "m/s"});
  }
  if (model.nlambda() == 0) return kinds;
  // Which constraint rows involve an x or y coordinate: those measure a length.
  dae::ModelData data = model.CreateData();
  model.CalcResidualTerms(model.InitialPositions(), model.InitialVelocities(),
                          Eigen::VectorXd::Zero(model.nu()), &data);
  std::vector<bool> length(model.nlambda(), false);
  for (int c = 0; c < data.phi_q.outerSize(); ++c) {
    if (c % 3 == 2) continue;
    for (dae::SparseMatrix::InnerIterator it(data.phi_q, c); it; ++it) {
      if (it.value() != 0.0) length[it.row()] = true;
    }
  }
  for (int r = 0; r < model.nlambda(); ++r) {
    kinds.push_back(length[r] ? ColumnKind{"force", "N"} : ColumnKind{"moment", "N m"});
  }
  return kinds;
}

FigureOptions MakeFigureOptions(bool plot, const std::string& format,
                                const std::vector<std::string>& columns,
                                const dae::DescriptorModel& model) {
  FigureOptions o;
  o.enabled = plot;
  if (!plot && !format.empty()) throw common::InputError("--format", "needs --plot");
  if (!plot && !columns.empty()) throw common::InputError("--columns", "needs --plot");
  if (!format.empty()) o.format = ParseImageFormat(format);
  std::vector<std::string> known = TrajectoryColumns(model);
  known.erase(known.begin());  // t: the x axis
  for (const std::string& c : columns) {
    if (c == "t") throw common::InputError("--columns", "'t' is the x axis of every figure");
    if (std::find(known.begin(), known.end(), c) == known.end()) {
      throw common::InputError("--columns",
                               "no column '" + c + "' in the trajectory" + DidYouMean(c, known));
    }
    if (std::find(o.columns.begin(), o.columns.end(), c) == o.columns.end()) {
      o.columns.push_back(c);
    }
  }
  return o;
}

namespace {

// A column of the trajectory with what it is.
struct ColumnData {
  std::string name;
  ColumnKind kind;
  std::vector<double> values;
};

std::vector<ColumnData> TrajectoryData(const dae::DescriptorModel& model,
                                       const dae::Trajectory& tr) {
  const std::vector<std::string> names = TrajectoryColumns(model);
  const std::vector<ColumnKind> kinds = TrajectoryColumnKinds(model);
  std::vector<ColumnData> out;
  size_t c = 1;  // after t
  for (const Eigen::MatrixXd* m : {&tr.u, &tr.q, &tr.v, &tr.lambda}) {
    for (Eigen::Index r = 0; r < m->rows(); ++r, ++c) {
      ColumnData d{names[c], kinds[c], {}};
      for (Eigen::Index k = 0; k < m->cols(); ++k) d.values.push_back((*m)(r, k));
      out.push_back(std::move(d));
    }
  }
  return out;
}

// One panel per kind of column (in order of first appearance), split into small multiples of
// kCurvesPerPanel curves on one y range when a kind has more.
Figure GroupedFigure(const std::string& title, const std::vector<const ColumnData*>& columns,
                     const std::vector<double>& t) {
  std::vector<std::pair<std::string, std::vector<const ColumnData*>>> groups;
  for (const ColumnData* c : columns) {
    const std::string label = AxisLabel(c->kind.quantity, c->kind.unit);
    auto g = std::find_if(groups.begin(), groups.end(),
                          [&](const auto& entry) { return entry.first == label; });
    if (g == groups.end()) g = groups.insert(groups.end(), {label, {}});
    g->second.push_back(c);
  }
  Figure f;
  f.title = title;
  f.x_label = AxisLabel("t", "s");
  for (size_t g = 0; g < groups.size(); ++g) {
    const auto& members = groups[g].second;
    const bool split = members.size() > static_cast<size_t>(kCurvesPerPanel);
    for (size_t first = 0; first < members.size(); first += kCurvesPerPanel) {
      const size_t last = std::min(members.size(), first + kCurvesPerPanel);
      Panel p;
      p.y_label = groups[g].first;
      if (split) {
        p.y_group = static_cast<int>(g);
        p.title = members[first]->name + " .. " + members[last - 1]->name;
      }
      for (size_t k = first; k < last; ++k) {
        p.series.push_back({members[k]->name, t, members[k]->values, false});
      }
      f.panels.push_back(std::move(p));
    }
  }
  const size_t n = f.panels.size();
  f.grid_columns = n > 12 ? 3 : n > 3 ? 2 : 1;
  return f;
}

}  // namespace

std::vector<std::string> WriteTrajectoryPlots(const std::string& dir,
                                              const dae::DescriptorModel& model,
                                              const dae::Trajectory& tr, const std::string& title,
                                              const FigureOptions& options) {
  const std::vector<ColumnData> data = TrajectoryData(model, tr);
  const std::string ext = "." + ImageExtension(options.format);
  std::vector<std::string> written;
  auto write = [&](const std::string& what, const std::vector<const ColumnData*>& columns,
                   const std::string& name) {
    if (columns.empty()) return;
    WriteFigure(GroupedFigure(title + ": " + what, columns, tr.t), dir + "/" + name + ext,
                options.format);
    written.push_back(dir + "/" + name + ext);
  };
  if (!options.columns.empty()) {
    std::vector<const ColumnData*> chosen;
    for (const std::string& name : options.columns) {
      for (const ColumnData& d : data) {
        if (d.name == name) chosen.push_back(&d);
      }
    }
    write("chosen columns", chosen, "columns");
    return written;
  }
  // The four groups of trajectory.csv, in its order.
  const int counts[4] = {model.nu(), model.nq(), model.nv(), model.nlambda()};
  const char* whats[4] = {"controls", "coordinates", "velocities", "reaction forces (multipliers)"};
  const char* names[4] = {"controls", "coordinates", "velocities", "reactions"};
  size_t offset = 0;
  for (int g = 0; g < 4; ++g) {
    std::vector<const ColumnData*> columns;
    for (int k = 0; k < counts[g]; ++k) columns.push_back(&data[offset + k]);
    offset += counts[g];
    write(whats[g], columns, names[g]);
  }
  return written;
}

Figure ComparisonFigure(const std::string& name, const std::string& unit, const PlotSeries& a,
                        const PlotSeries& b, const std::vector<double>& difference) {
  Figure f;
  f.title = name + ": A solid, B dashed; A - B below";
  f.x_label = AxisLabel("t", "s");
  Panel overlay;
  overlay.y_label = AxisLabel(name, unit);
  overlay.series = {a, b};
  overlay.series[0].dashed = false;
  overlay.series[1].dashed = true;
  Panel diff;
  diff.y_label = AxisLabel("A - B", unit);
  diff.series = {{"A - B", a.x, difference, false}};
  diff.first_colour = 3;  // red: not one of the overlay's colours
  f.panels = {overlay, diff};
  return f;
}

}  // namespace apps
