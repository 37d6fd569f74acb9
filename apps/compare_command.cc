// dmoc compare DIR_A DIR_B: how far two runs are apart (a descriptor solve against its
// minimal-coordinate reference, or two parameter settings): the difference of J and, for every
// trajectory column the two share, the largest difference over time. Rows of B are linearly
// interpolated onto A's times when the grids differ.
#include <algorithm>
#include <cmath>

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

}  // namespace

int RunCompare(const std::string& dir_a, const std::string& dir_b, bool plot,
               const std::vector<std::string>& plot_columns) {
  const nlohmann::json sa = ReadSummary(dir_a), sb = ReadSummary(dir_b);
  const CsvTable a = ReadCsv(dir_a + "/trajectory.csv"), b = ReadCsv(dir_b + "/trajectory.csv");
  const int ta = a.Column("t"), tb = b.Column("t");
  if (ta < 0) throw common::InputError(dir_a + "/trajectory.csv", "no column 't'");
  if (tb < 0) throw common::InputError(dir_b + "/trajectory.csv", "no column 't'");
  if (a.rows.empty() || b.rows.empty()) {
    throw common::InputError(a.rows.empty() ? dir_a : dir_b, "trajectory.csv has no rows");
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

  if (plot) {
    // One figure per shared column group would be many files for a chain: one figure per
    // shared column, A solid and B dashed, for the first dozen columns.
    for (const std::string& name : plot_columns) {
      if (a.Column(name) < 0 || b.Column(name) < 0) {
        fmt::print(stderr, "error: compare --columns: no column '{}' in both {} and {}\n", name,
                   dir_a, dir_b);
        return kExitInputError;
      }
    }
    int written = 0;
    for (size_t c = 0; c < a.columns.size() && (written < 12 || !plot_columns.empty()); ++c) {
      const int cb = b.Column(a.columns[c]);
      if (static_cast<int>(c) == ta || cb < 0) continue;
      if (!plot_columns.empty() && std::find(plot_columns.begin(), plot_columns.end(),
                                             a.columns[c]) == plot_columns.end())
        continue;
      Figure f;
      f.title = a.columns[c] + ": A solid, B dashed";
      f.x_label = "t";
      f.y_label = a.columns[c];
      PlotSeries pa, pb;
      pa.label = "A " + dir_a;
      pb.label = "B " + dir_b;
      pb.dashed = true;
      for (const auto& r : a.rows) pa.x.push_back(r[ta]), pa.y.push_back(r[c]);
      for (const auto& r : b.rows) pb.x.push_back(r[tb]), pb.y.push_back(r[cb]);
      f.series = {pa, pb};
      const std::string path = dir_a + "/compare_" + a.columns[c] + ".png";
      WritePng(f, path);
      fmt::print("  wrote {}\n", path);
      ++written;
    }
  }
  return kExitOk;
}

}  // namespace apps
