// dmoc compare DIR_A DIR_B: how far two runs are apart (a descriptor solve against its
// minimal-coordinate reference, or two parameter settings): the difference of J and, for every
// trajectory column the two share, the largest difference over time. Rows of B are linearly
// interpolated onto A's times when the grids differ.
#include <algorithm>
#include <cmath>
#include <map>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "apps/commands.h"
#include "apps/outputs.h"
#include "apps/plot.h"
#include "common/input_error.h"

namespace apps {
namespace {

nlohmann::json ReadSummary(const std::string& dir) {
  const std::string path = dir + "/summary.json";
  try {
    return nlohmann::json::parse(ReadWholeFile(path));
  } catch (const nlohmann::json::exception& e) {
    throw common::InputError(path, std::string("not valid JSON: ") + e.what());
  }
}

// Column `c` of table b at time t (linear interpolation, clamped at the ends).
double Interpolate(const CsvTable& b, int tcol, int c, double t) {
  const auto& rows = b.rows;
  if (t <= rows.front()[tcol]) return rows.front()[c];
  if (t >= rows.back()[tcol]) return rows.back()[c];
  size_t k = 1;
  while (rows[k][tcol] < t) ++k;
  const double t0 = rows[k - 1][tcol], t1 = rows[k][tcol];
  const double s = t1 > t0 ? (t - t0) / (t1 - t0) : 0.0;
  return (1 - s) * rows[k - 1][c] + s * rows[k][c];
}

// The unit of every column A's summary.json names (written since column_units exists; older
// outputs get axes without units).
std::map<std::string, std::string> ColumnUnits(const nlohmann::json& summary) {
  std::map<std::string, std::string> units;
  const auto columns = summary.find("columns"), unit = summary.find("column_units");
  if (columns == summary.end() || unit == summary.end() || !columns->is_array() ||
      !unit->is_array() || columns->size() != unit->size()) {
    return units;
  }
  for (size_t k = 0; k < columns->size(); ++k) {
    if ((*columns)[k].is_string() && (*unit)[k].is_string()) units[(*columns)[k]] = (*unit)[k];
  }
  return units;
}

// One figure per shared column (the named ones, or the first dozen): A over B, and A - B.
void WriteComparisonFigures(const CsvTable& a, const CsvTable& b, const nlohmann::json& summary_a,
                            const std::string& dir_a, const std::string& dir_b, bool same_grid,
                            const std::vector<std::string>& columns, ImageFormat format) {
  const int ta = a.Column("t"), tb = b.Column("t");
  const std::map<std::string, std::string> units = ColumnUnits(summary_a);
  if (units.empty()) {
    fmt::print("  note: {}/summary.json has no column_units (an older dmoc): axes without units\n",
               dir_a);
  }
  int written = 0;
  for (size_t c = 0; c < a.columns.size() && (written < 12 || !columns.empty()); ++c) {
    const std::string& name = a.columns[c];
    const int cb = b.Column(name);
    if (static_cast<int>(c) == ta || cb < 0) continue;
    if (!columns.empty() && std::find(columns.begin(), columns.end(), name) == columns.end()) {
      continue;
    }
    PlotSeries pa{"A " + dir_a, {}, {}, false}, pb{"B " + dir_b, {}, {}, true};
    std::vector<double> difference;
    for (size_t k = 0; k < a.rows.size(); ++k) {
      const double t = a.rows[k][ta];
      pa.x.push_back(t);
      pa.y.push_back(a.rows[k][c]);
      const double vb = same_grid ? b.rows[k][cb] : Interpolate(b, tb, cb, t);
      difference.push_back(a.rows[k][c] - vb);
    }
    for (const auto& r : b.rows) pb.x.push_back(r[tb]), pb.y.push_back(r[cb]);
    const auto unit = units.find(name);
    const Figure f = ComparisonFigure(name, unit == units.end() ? "" : unit->second, pa, pb,
                                      difference);
    const std::string path = dir_a + "/compare_" + name + "." + ImageExtension(format);
    WriteFigure(f, path, format);
    fmt::print("  wrote {}\n", path);
    ++written;
  }
}

}  // namespace

int RunCompare(const std::string& dir_a, const std::string& dir_b, bool plot,
               const std::vector<std::string>& plot_columns, const std::string& plot_format) {
  const nlohmann::json sa = ReadSummary(dir_a), sb = ReadSummary(dir_b);
  const CsvTable a = ReadCsv(dir_a + "/trajectory.csv"), b = ReadCsv(dir_b + "/trajectory.csv");
  if (!plot && !plot_format.empty()) throw common::InputError("--format", "needs --plot");
  if (!plot && !plot_columns.empty()) throw common::InputError("--columns", "needs --plot");
  const ImageFormat format = ParseImageFormat(plot_format.empty() ? "png" : plot_format);
  const int ta = a.Column("t"), tb = b.Column("t");
  if (ta < 0) throw common::InputError(dir_a + "/trajectory.csv", "no column 't'");
  if (tb < 0) throw common::InputError(dir_b + "/trajectory.csv", "no column 't'");
  if (a.rows.empty() || b.rows.empty()) {
    throw common::InputError(a.rows.empty() ? dir_a : dir_b, "trajectory.csv has no rows");
  }
  for (const std::string& name : plot_columns) {
    if (a.Column(name) < 0 || b.Column(name) < 0 || name == "t") {
      throw common::InputError("compare --columns", "no column '" + name + "' in both " + dir_a +
                                                        " and " + dir_b);
    }
  }

  fmt::print("A: {} ({} of {})\nB: {} ({} of {})\n", dir_a, sa.value("command", "?"),
             sa.value("problem", "?"), dir_b, sb.value("command", "?"), sb.value("problem", "?"));
  if (sa.contains("J") && sb.contains("J") && sa["J"].is_number() && sb["J"].is_number()) {
    const double ja = sa["J"], jb = sb["J"];
    fmt::print("J: A {:.12g}  B {:.12g}  A - B {:.4g}  relative {:.3g}\n", ja, jb, ja - jb,
               (ja - jb) / std::max(1.0, std::fabs(jb)));
  }
  const bool same_grid =
      a.rows.size() == b.rows.size() &&
      std::equal(a.rows.begin(), a.rows.end(), b.rows.begin(),
                 [&](const auto& x, const auto& y) { return std::fabs(x[ta] - y[tb]) < 1e-12; });
  fmt::print("time grid: {}\n", same_grid ? "the same" : "different (B interpolated onto A's)");
  fmt::print("{:<20} {:>14} {:>10} {:>14} {:>14}\n", "column", "max |A - B|", "at t",
             "max |A|", "relative");
  std::vector<std::string> only_a, only_b;
  for (size_t c = 0; c < a.columns.size(); ++c) {
    if (static_cast<int>(c) == ta) continue;
    const int cb = b.Column(a.columns[c]);
    if (cb < 0) {
      only_a.push_back(a.columns[c]);
      continue;
    }
    double worst = 0.0, at = a.rows.front()[ta], scale = 0.0;
    for (size_t k = 0; k < a.rows.size(); ++k) {
      const double t = a.rows[k][ta];
      const double vb = same_grid ? b.rows[k][cb] : Interpolate(b, tb, cb, t);
      const double d = std::fabs(a.rows[k][c] - vb);
      scale = std::max(scale, std::fabs(a.rows[k][c]));
      if (d > worst || std::isnan(d)) {
        worst = d;
        at = t;
      }
    }
    fmt::print("{:<20} {:>14.4g} {:>10.4g} {:>14.4g} {:>14.3g}\n", a.columns[c], worst, at,
               scale, worst / std::max(1.0, scale));
  }
  for (const std::string& c : b.columns) {
    if (a.Column(c) < 0) only_b.push_back(c);
  }
  auto list = [](const std::vector<std::string>& v) {
    std::string s;
    for (const std::string& x : v) s += " " + x;
    return s;
  };
  if (!only_a.empty()) fmt::print("only in A:{}\n", list(only_a));
  if (!only_b.empty()) fmt::print("only in B:{}\n", list(only_b));

  if (plot) WriteComparisonFigures(a, b, sa, dir_a, dir_b, same_grid, plot_columns, format);
  return kExitOk;
}

}  // namespace apps
