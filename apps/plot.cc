#include "apps/plot.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <cairo.h>
#include <fmt/format.h>

#include "apps/outputs.h"
#include "common/input_error.h"

namespace apps {
namespace {

// Tableau 10: distinguishable, and readable on white.
const double kPalette[10][3] = {{0.122, 0.467, 0.706}, {1.000, 0.498, 0.055},
                                {0.173, 0.627, 0.173}, {0.839, 0.153, 0.157},
                                {0.580, 0.404, 0.741}, {0.549, 0.337, 0.294},
                                {0.890, 0.467, 0.761}, {0.498, 0.498, 0.498},
                                {0.737, 0.741, 0.133}, {0.090, 0.745, 0.812}};
constexpr size_t kMaxLegendEntries = 12;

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

}  // namespace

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

void WritePng(const Figure& fig, const std::string& path, int width, int height) {
  // Data range, padded; a flat series gets a unit band so that it is visible.
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
  for (const PlotSeries& s : fig.series) {
    for (size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      x0 = std::min(x0, s.x[i]);
      x1 = std::max(x1, s.x[i]);
      y0 = std::min(y0, s.y[i]);
      y1 = std::max(y1, s.y[i]);
    }
  }
  if (!std::isfinite(x0)) x0 = 0, x1 = 1, y0 = 0, y1 = 1;
  if (x1 <= x0) x1 = x0 + 1;
  if (y1 - y0 <= 1e-12 * std::max(1.0, std::fabs(y0))) {
    const double pad = std::max(1.0, std::fabs(y0)) * 0.5;
    y0 -= pad;
    y1 += pad;
  } else {
    const double pad = 0.05 * (y1 - y0);
    y0 -= pad;
    y1 += pad;
  }
  const std::vector<double> xt = NiceTicks(x0, x1), yt = NiceTicks(y0, y1);
  const double xstep = xt.size() > 1 ? xt[1] - xt[0] : 1.0;
  const double ystep = yt.size() > 1 ? yt[1] - yt[0] : 1.0;

  cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, width, height);
  cairo_t* cr = cairo_create(surface);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);

  // Plot area: room for tick labels on the left and below, title on top.
  cairo_set_font_size(cr, 13);
  double label_width = 0;
  for (double t : yt) {
    cairo_text_extents_t e;
    cairo_text_extents(cr, TickLabel(t, ystep).c_str(), &e);
    label_width = std::max(label_width, e.width);
  }
  const double left = 40 + label_width, right = width - 20.0, top = 45, bottom = height - 60.0;
  auto px = [&](double x) { return left + (x - x0) / (x1 - x0) * (right - left); };
  auto py = [&](double y) { return bottom - (y - y0) / (y1 - y0) * (bottom - top); };

  // Grid and ticks.
  cairo_set_line_width(cr, 1);
  for (double t : xt) {
    cairo_set_source_rgb(cr, 0.9, 0.9, 0.9);
    cairo_move_to(cr, std::round(px(t)) + 0.5, top);
    cairo_line_to(cr, std::round(px(t)) + 0.5, bottom);
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
    TextAt(cr, TickLabel(t, xstep), px(t), bottom + 8, 0.5, 0.0);
  }
  for (double t : yt) {
    cairo_set_source_rgb(cr, 0.9, 0.9, 0.9);
    cairo_move_to(cr, left, std::round(py(t)) + 0.5);
    cairo_line_to(cr, right, std::round(py(t)) + 0.5);
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
    TextAt(cr, TickLabel(t, ystep), left - 8, py(t), 1.0, 0.5);
  }
  cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
  cairo_rectangle(cr, left + 0.5, top + 0.5, right - left, bottom - top);
  cairo_stroke(cr);

  // Labels and title.
  TextAt(cr, fig.x_label, 0.5 * (left + right), height - 12.0, 0.5, 1.0);
  cairo_save(cr);
  cairo_translate(cr, 14, 0.5 * (top + bottom));
  cairo_rotate(cr, -M_PI / 2);
  TextAt(cr, fig.y_label, 0, 0, 0.5, 0.5);
  cairo_restore(cr);
  cairo_set_font_size(cr, 16);
  TextAt(cr, fig.title, 0.5 * (left + right), 14, 0.5, 0.0);

  // Series, clipped to the plot area.
  cairo_save(cr);
  cairo_rectangle(cr, left, top, right - left, bottom - top);
  cairo_clip(cr);
  cairo_set_line_width(cr, 2);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  for (size_t k = 0; k < fig.series.size(); ++k) {
    const PlotSeries& s = fig.series[k];
    const double* c = kPalette[k % 10];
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

  // Legend, top right inside the plot area.
  if (!fig.series.empty()) {
    cairo_set_font_size(cr, 12);
    const size_t shown = std::min(fig.series.size(), kMaxLegendEntries);
    std::vector<std::string> labels;
    for (size_t k = 0; k < shown; ++k) labels.push_back(fig.series[k].label);
    if (fig.series.size() > shown) {
      labels.push_back(fmt::format("... and {} more", fig.series.size() - shown));
    }
    double w = 0;
    for (const std::string& l : labels) {
      cairo_text_extents_t e;
      cairo_text_extents(cr, l.c_str(), &e);
      w = std::max(w, e.width);
    }
    const double row = 17, box_w = w + 50, box_h = row * labels.size() + 8;
    const double bx = right - box_w - 8, by = top + 8;
    cairo_set_dash(cr, nullptr, 0, 0);
    cairo_set_source_rgba(cr, 1, 1, 1, 0.85);
    cairo_rectangle(cr, bx, by, box_w, box_h);
    cairo_fill_preserve(cr);
    cairo_set_source_rgb(cr, 0.7, 0.7, 0.7);
    cairo_set_line_width(cr, 1);
    cairo_stroke(cr);
    for (size_t k = 0; k < labels.size(); ++k) {
      const double y = by + 4 + row * (k + 0.5);
      if (k < shown) {
        const double* c = kPalette[k % 10];
        cairo_set_source_rgb(cr, c[0], c[1], c[2]);
        const double dash[] = {6.0, 3.0};
        cairo_set_dash(cr, dash, fig.series[k].dashed ? 2 : 0, 0);
        cairo_set_line_width(cr, 2);
        cairo_move_to(cr, bx + 8, y);
        cairo_line_to(cr, bx + 34, y);
        cairo_stroke(cr);
        cairo_set_dash(cr, nullptr, 0, 0);
      }
      cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
      TextAt(cr, labels[k], bx + 42, y, 0.0, 0.5);
    }
  }

  cairo_destroy(cr);
  std::string png;
  const cairo_status_t status = cairo_surface_write_to_png_stream(surface, AppendToString, &png);
  cairo_surface_destroy(surface);
  if (status != CAIRO_STATUS_SUCCESS) {
    throw common::InputError(path, std::string("cannot render the plot: ") +
                                    cairo_status_to_string(status));
  }
  WriteFileAtomically(path, png);
}

std::vector<std::string> WriteTrajectoryPlots(const std::string& dir,
                                              const dae::DescriptorModel& model,
                                              const dae::Trajectory& tr,
                                              const std::string& title) {
  auto figure = [&](const std::string& what, const std::string& y_label,
                    const std::vector<std::string>& names, const Eigen::MatrixXd& values) {
    Figure f;
    f.title = title + ": " + what;
    f.x_label = "t";
    f.y_label = y_label;
    for (Eigen::Index r = 0; r < values.rows(); ++r) {
      PlotSeries s;
      s.label = names[r];
      s.x = tr.t;
      for (Eigen::Index c = 0; c < values.cols(); ++c) s.y.push_back(values(r, c));
      f.series.push_back(s);
    }
    return f;
  };
  std::vector<std::string> written;
  auto write = [&](const Figure& f, const std::string& name) {
    WritePng(f, dir + "/" + name);
    written.push_back(dir + "/" + name);
  };
  write(figure("controls", "u", model.input_names(), tr.u), "controls.png");
  write(figure("coordinates", "q", model.coordinate_names(), tr.q), "coordinates.png");
  write(figure("velocities", "q'", model.velocity_names(), tr.v), "velocities.png");
  if (model.nlambda() > 0) {
    write(figure("reaction forces (multipliers)", "lambda", model.multiplier_names(), tr.lambda),
          "reactions.png");
  }
  return written;
}

}  // namespace apps
