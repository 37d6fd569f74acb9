// Figures with cairo, as PNG, PDF or SVG: one or several panels of line plots on a shared time
// axis, each with "nice" ticks (1, 2, 5 x 10^k), grid, a y label with its unit and the legend
// outside the data (to the right of its panel). Several series may overlay (a descriptor solution
// against its reference: the second one dashed). No plotting stack needed, text through cairo's
// toy font API.
//
// The trajectory figures group the columns by what they are (positions in m apart from angles in
// rad, and so on) and give each group its own panel; a group of more than kCurvesPerPanel curves
// (a chain's links) becomes small multiples of kCurvesPerPanel curves each, on one y range, so
// that no colour repeats within a panel.
#pragma once

#include <string>
#include <vector>

#include "dae/descriptor_model.h"
#include "dae/trajectory.h"

namespace apps {

enum class ImageFormat { kPng, kPdf, kSvg };

// "png", "pdf" or "svg"; anything else throws common::InputError("--format", ...).
ImageFormat ParseImageFormat(const std::string& name);
std::string ImageExtension(ImageFormat format);  // "png", "pdf", "svg"

struct PlotSeries {
  std::string label;
  std::vector<double> x, y;
  bool dashed = false;
  int colour = -1;         // palette index; -1: the panel's first_colour + the series' index
  bool in_legend = true;   // false: drawn without a legend entry (a mechanism's links)
};

struct Panel {
  std::string title;    // above the axes; may be empty
  std::string y_label;  // with its unit: "angle [rad]"
  std::vector<PlotSeries> series;
  int y_group = -1;      // panels with the same y_group >= 0 share one y range
  int first_colour = 0;  // palette index of the first series
  // One length unit on both axes (a drawing in the plane): the shorter range is widened about
  // its centre to the axes' aspect. Meant for a figure of one panel.
  bool equal_aspect = false;
};

struct Figure {
  std::string title, x_label;
  // A figure of one panel: y_label and series. Of several: panels (y_label and series unused),
  // row by row in grid_columns columns, all on the x range of the whole figure.
  std::string y_label;
  std::vector<PlotSeries> series;
  std::vector<Panel> panels;
  int grid_columns = 1;
};

constexpr int kCurvesPerPanel = 8;

// Renders and writes the file atomically. width and height are pixels (PNG) or points (PDF,
// SVG); 0 chooses them from the panel grid. Throws common::InputError(path, ...) if rendering
// or writing fails.
void WriteFigure(const Figure& figure, const std::string& path, ImageFormat format, int width = 0,
                 int height = 0);
void WritePng(const Figure& figure, const std::string& path, int width = 900, int height = 540);

// Tick positions covering [lo, hi] with about `target` steps of 1, 2 or 5 x 10^k.
std::vector<double> NiceTicks(double lo, double hi, int target = 6);

// What a column of trajectory.csv is, for its axis label.
struct ColumnKind {
  std::string quantity;  // "time", "position", "angle", "velocity", "angular velocity",
                         // "force", "torque" (an input), "moment" (a multiplier)
  std::string unit;      // "s", "m", "rad", "m/s", "rad/s", "N", "N m"
};

// One per column of TrajectoryColumns(model), in that order: t in s; an input a force in N
// (force_x, force_y) or a torque in N m; coordinates x, y in m and theta in rad; velocities in
// m/s and rad/s. A multiplier is the generalized force of one constraint row, so its unit is
// energy over the row's unit: a row that measures a length (it involves an x or y coordinate:
// both rows of a revolute joint, a translational joint's fn, a linear constraint with an x or y
// term) gives a force in N, a row that measures an angle (a translational joint's m, a linear
// constraint on angles only) a moment in N m. Read from the constraint Jacobian at the initial
// positions, whose x and y entries of such rows are never all zero.
std::vector<ColumnKind> TrajectoryColumnKinds(const dae::DescriptorModel& model);

// "angle [rad]"; the quantity alone when the unit is empty.
std::string AxisLabel(const std::string& quantity, const std::string& unit);

// --plot, --format and --columns of simulate, solve and reference.
struct FigureOptions {
  bool enabled = false;
  ImageFormat format = ImageFormat::kPng;
  std::vector<std::string> columns;  // empty: the four standard figures
};

// Checks the options against the model's columns before any work is done: an unknown column
// throws common::InputError("--columns", "no column 'x' ..." with a "did you mean"), as does
// `t` (the x axis); --format or --columns without --plot is an error too.
FigureOptions MakeFigureOptions(bool plot, const std::string& format,
                                const std::vector<std::string>& columns,
                                const dae::DescriptorModel& model);

// The figures of a trajectory in `dir`: without columns controls, coordinates, velocities and
// reactions (only when the model has joints), with columns one figure `columns`; the extension
// is the format's. Returns the paths written.
std::vector<std::string> WriteTrajectoryPlots(const std::string& dir,
                                              const dae::DescriptorModel& model,
                                              const dae::Trajectory& trajectory,
                                              const std::string& title,
                                              const FigureOptions& options);

// compare --plot: column `name` (in `unit`, empty when unknown) of run A (solid) and B
// (dashed) on one panel, A - B (on A's times, B interpolated) on a second panel below in the same
// unit, where curves 1e-8 apart are told apart.
Figure ComparisonFigure(const std::string& name, const std::string& unit, const PlotSeries& a,
                        const PlotSeries& b, const std::vector<double>& difference);

}  // namespace apps
