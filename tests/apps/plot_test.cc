// The figures: tick placement, a rendered file with the asked size and visible lines, every
// format, the unit of every kind of column, --columns and --format on the command line, small
// multiples for a chain, and compare's difference panel.
#include "apps/plot.h"

#include <cairo.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>

#include "apps/loaded_problem.h"
#include "apps/outputs.h"
#include "common/input_error.h"
#include "tests/apps/run_dmoc.h"

namespace apps {
namespace {

TEST(Plot, NiceTicksAreRoundNumbersCoveringTheRange) {
  const std::vector<double> unit = NiceTicks(0.0, 1.0);
  ASSERT_EQ(unit.size(), 6u);
  for (size_t i = 0; i < unit.size(); ++i) EXPECT_NEAR(unit[i], 0.2 * i, 1e-12);
  const std::vector<double> forces = NiceTicks(-53.0, 105.0);  // step 20 ... or 50
  ASSERT_GE(forces.size(), 3u);
  const double step = forces[1] - forces[0];
  EXPECT_TRUE(std::abs(step - 20) < 1e-9 || std::abs(step - 50) < 1e-9) << step;
  EXPECT_GE(forces.front(), -53.0);
  EXPECT_LE(forces.back(), 105.0);
  EXPECT_LT(forces.front() - step, -53.0);  // no tick left out at either end
  EXPECT_GT(forces.back() + step, 105.0);
}

TEST(Plot, WritesAPngOfTheAskedSizeWithBothSeriesDrawn) {
  Figure f;
  f.title = "test";
  f.x_label = "t";
  f.y_label = "y";
  PlotSeries a, b;
  a.label = "a";
  b.label = "b";
  b.dashed = true;
  for (int i = 0; i <= 50; ++i) {
    a.x.push_back(i / 50.0);
    a.y.push_back(i / 50.0);
    b.x.push_back(i / 50.0);
    b.y.push_back(1 - i / 50.0);
  }
  f.series = {a, b};
  const std::string path = apps_test::MakeTempDir() + "/f.png";
  WritePng(f, path, 400, 300);
  cairo_surface_t* s = cairo_image_surface_create_from_png(path.c_str());
  ASSERT_EQ(cairo_surface_status(s), CAIRO_STATUS_SUCCESS);
  EXPECT_EQ(cairo_image_surface_get_width(s), 400);
  EXPECT_EQ(cairo_image_surface_get_height(s), 300);
  // Count pixels of the first two palette colours (blue-ish and orange-ish).
  const unsigned char* data = cairo_image_surface_get_data(s);
  const int stride = cairo_image_surface_get_stride(s);
  int blue = 0, orange = 0;
  for (int y = 0; y < 300; ++y) {
    for (int x = 0; x < 400; ++x) {
      const uint32_t p = *reinterpret_cast<const uint32_t*>(data + y * stride + 4 * x);
      const int r = (p >> 16) & 0xff, g = (p >> 8) & 0xff, bl = p & 0xff;
      blue += bl > 150 && r < 80;
      orange += r > 200 && g > 90 && g < 160 && bl < 60;
    }
  }
  cairo_surface_destroy(s);
  EXPECT_GT(blue, 200);
  EXPECT_GT(orange, 100);
}

Figure TwoLines() {
  Figure f;
  f.title = "test";
  f.x_label = "t [s]";
  f.y_label = "y [m]";
  PlotSeries a{"a", {0, 0.5, 1}, {0, 1, 0}, false}, b{"b", {0, 1}, {1, 0}, true};
  f.series = {a, b};
  return f;
}

struct Image {
  int width = 0, height = 0;
  std::vector<uint32_t> pixels;  // ARGB, row by row
  int Count(int y0, int y1, bool (*match)(int r, int g, int b)) const {
    int n = 0;
    for (int y = y0; y < y1; ++y) {
      for (int x = 0; x < width; ++x) {
        const uint32_t p = pixels[static_cast<size_t>(y) * width + x];
        n += match((p >> 16) & 0xff, (p >> 8) & 0xff, p & 0xff);
      }
    }
    return n;
  }
};

Image ReadPng(const std::string& path) {
  Image image;
  cairo_surface_t* s = cairo_image_surface_create_from_png(path.c_str());
  EXPECT_EQ(cairo_surface_status(s), CAIRO_STATUS_SUCCESS) << path;
  if (cairo_surface_status(s) == CAIRO_STATUS_SUCCESS) {
    image.width = cairo_image_surface_get_width(s);
    image.height = cairo_image_surface_get_height(s);
    const unsigned char* data = cairo_image_surface_get_data(s);
    const int stride = cairo_image_surface_get_stride(s);
    for (int y = 0; y < image.height; ++y) {
      for (int x = 0; x < image.width; ++x) {
        image.pixels.push_back(*reinterpret_cast<const uint32_t*>(data + y * stride + 4 * x));
      }
    }
  }
  cairo_surface_destroy(s);
  return image;
}

// The palette's red (214, 39, 40), which compare's difference curve is drawn in.
bool IsRed(int r, int g, int b) { return r > 180 && g < 80 && b < 80; }

TEST(Plot, WritesEveryFormatAsAValidFile) {
  const std::string dir = apps_test::MakeTempDir();
  WriteFigure(TwoLines(), dir + "/f.png", ImageFormat::kPng);
  WriteFigure(TwoLines(), dir + "/f.pdf", ImageFormat::kPdf);
  WriteFigure(TwoLines(), dir + "/f.svg", ImageFormat::kSvg);
  const std::string png = apps_test::ReadFile(dir + "/f.png");
  EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  const Image image = ReadPng(dir + "/f.png");
  EXPECT_EQ(image.width, 900);
  EXPECT_EQ(image.height, 540);
  const std::string pdf = apps_test::ReadFile(dir + "/f.pdf");
  EXPECT_EQ(pdf.substr(0, 5), "%PDF-");
  EXPECT_NE(pdf.rfind("%%EOF"), std::string::npos);  // the document was finished
  EXPECT_NE(pdf.find("/MediaBox [ 0 0 900 540 ]"), std::string::npos);
  const std::string svg = apps_test::ReadFile(dir + "/f.svg");
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
  EXPECT_NE(svg.find("width=\"900"), std::string::npos) << svg.substr(0, 300);
  EXPECT_EQ(ParseImageFormat("svg"), ImageFormat::kSvg);
  EXPECT_EQ(ImageExtension(ImageFormat::kPdf), "pdf");
  EXPECT_THROW(ParseImageFormat("jpg"), common::InputError);
}

// Revolute (fx, fy: forces), translational (fn force, m moment), linear constraints on a length
// (force) and on angles only (moment), inputs along x and y (N) and a torque (N m).
const char* const kEveryKind = R"(
bodies:
  rod: {mass: 1, inertia: 1, position: [0.5, 0]}
  cart: {mass: 1, inertia: 1, position: [0, -1]}
  block: {mass: 1, inertia: 1, position: [2, 0]}
joints:
  pin: {type: revolute, body: rod, point: [-0.5, 0], other: ground, other_point: [0, 0]}
  rail: {type: translational, body: ground, point: [0, -1], axis: [1, 0], other: cart}
  level: {type: linear, terms: {block.y: 1}}
  twist: {type: linear, terms: {block.theta: 1, rod.theta: -1}}
inputs:
  push: {type: force_x, body: cart}
  lift: {type: force_y, body: block}
  turn: {type: torque, body: rod}
horizon: {t0: 0, tf: 1}
cost: {running: [{type: control, inputs: all, weight: 1}]}
)";

TEST(Plot, EveryColumnKindGetsItsUnit) {
  const std::string file = apps_test::MakeTempDir() + "/kinds.yaml";
  apps_test::WriteFile(file, kEveryKind);
  const LoadedProblem p = LoadProblem(file, {});
  const std::vector<std::string> names = TrajectoryColumns(*p.model);
  const std::vector<ColumnKind> kinds = TrajectoryColumnKinds(*p.model);
  ASSERT_EQ(names.size(), kinds.size());
  std::map<std::string, std::string> label;
  for (size_t k = 0; k < names.size(); ++k) {
    label[names[k]] = AxisLabel(kinds[k].quantity, kinds[k].unit);
  }
  const std::map<std::string, std::string> expected = {{"t", "time [s]"},
                                                       {"push", "force [N]"},
                                                       {"lift", "force [N]"},
                                                       {"turn", "torque [N m]"},
                                                       {"rod.x", "position [m]"},
                                                       {"rod.y", "position [m]"},
                                                       {"rod.theta", "angle [rad]"},
                                                       {"block.theta", "angle [rad]"},
                                                       {"cart.vx", "velocity [m/s]"},
                                                       {"cart.vy", "velocity [m/s]"},
                                                       {"cart.omega", "angular velocity [rad/s]"},
                                                       {"pin.fx", "force [N]"},
                                                       {"pin.fy", "force [N]"},
                                                       {"rail.fn", "force [N]"},
                                                       {"rail.m", "moment [N m]"},
                                                       {"level.f", "force [N]"},
                                                       {"twist.f", "moment [N m]"}};
  for (const auto& [name, want] : expected) {
    ASSERT_TRUE(label.count(name)) << name;
    EXPECT_EQ(label[name], want) << name;
  }
  EXPECT_EQ(names.size(), 1u + 3 + 9 + 9 + 6);
  EXPECT_EQ(AxisLabel("A - B", ""), "A - B");
}

TEST(Plot, SummaryRecordsTheUnitOfEveryColumn) {
  const std::string dir = apps_test::MakeTempDir();
  const apps_test::RunResult r = apps_test::RunDmoc(
      "simulate problems/sm-1c.yaml --set control.intervals=4 --out '" + dir + "/sim'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto s = nlohmann::json::parse(apps_test::ReadFile(dir + "/sim/summary.json"));
  ASSERT_EQ(s["columns"].size(), s["column_units"].size());
  std::map<std::string, std::string> unit;
  for (size_t k = 0; k < s["columns"].size(); ++k) unit[s["columns"][k]] = s["column_units"][k];
  EXPECT_EQ(unit["t"], "s");
  EXPECT_EQ(unit["u"], "N");  // SM-1c pushes along x
  EXPECT_EQ(unit["mass1.x"], "m");
  EXPECT_EQ(unit["mass1.omega"], "rad/s");
  EXPECT_EQ(unit["tie.f"], "N");
  EXPECT_EQ(unit["guide1.m"], "N m");
}

TEST(Plot, ColumnsPicksTheFiguresCurvesAndAnUnknownOneIsAnInputError) {
  const std::string dir = apps_test::MakeTempDir();
  const std::string run = "simulate problems/sm-1c.yaml --set control.intervals=4 --plot ";
  const apps_test::RunResult r =
      apps_test::RunDmoc(run + "--columns u,mass1.x,tie.f --format svg --out '" + dir + "/a'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(apps_test::ReadFile(dir + "/a/columns.svg").find("<svg"), std::string::npos);
  EXPECT_EQ(apps_test::ReadFile(dir + "/a/controls.svg"), "");  // only the chosen figure
  EXPECT_EQ(apps_test::ReadFile(dir + "/a/coordinates.png"), "");

  const apps_test::RunResult bad =
      apps_test::RunDmoc(run + "--columns u,mass1.xx --out '" + dir + "/b'");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--columns: no column 'mass1.xx'"), std::string::npos) << bad.err;
  EXPECT_NE(bad.err.find("did you mean 'mass1.x'"), std::string::npos) << bad.err;
  EXPECT_EQ(apps_test::ReadFile(dir + "/b/summary.json"), "");  // checked before any output

  const apps_test::RunResult format =
      apps_test::RunDmoc(run + "--format gif --out '" + dir + "/c'");
  EXPECT_EQ(format.exit_code, 2);
  EXPECT_NE(format.err.find("--format: unknown format 'gif'"), std::string::npos) << format.err;
  const apps_test::RunResult no_plot =
      apps_test::RunDmoc("simulate problems/sm-1c.yaml --columns u --out '" + dir + "/d'");
  EXPECT_EQ(no_plot.exit_code, 2);
  EXPECT_NE(no_plot.err.find("--columns: needs --plot"), std::string::npos) << no_plot.err;
}

TEST(Plot, PositionsAndAnglesOnSeparatePanelsAndAChainInSmallMultiples) {
  const std::string dir = apps_test::MakeTempDir();
  const apps_test::RunResult pd =
      apps_test::RunDmoc("simulate problems/pd-2b.yaml --plot --format png --out '" + dir + "/pd'");
  ASSERT_EQ(pd.exit_code, 0) << pd.err;
  // Two panels stacked (positions in m, the angle in rad): 900 wide, title band + 2 x 300.
  const Image pendulum = ReadPng(dir + "/pd/coordinates.png");
  EXPECT_EQ(pendulum.width, 900);
  EXPECT_EQ(pendulum.height, 40 + 2 * 300);
  // CH-16: 32 positions and 16 angles, 8 curves a panel: 4 + 2 panels in two columns.
  const apps_test::RunResult ch = apps_test::RunDmoc(
      "simulate problems/ch-16.yaml --set control.intervals=4 --plot --out '" + dir + "/ch'");
  ASSERT_EQ(ch.exit_code, 0) << ch.err;
  const Image chain = ReadPng(dir + "/ch/coordinates.png");
  EXPECT_EQ(chain.width, 2 * 640);
  EXPECT_EQ(chain.height, 40 + 3 * 300);
}

TEST(Plot, ComparisonFigureHasTheDifferenceInASecondPanel) {
  PlotSeries a{"A", {0, 1, 2}, {1, 2, 3}, false}, b{"B", {0, 2}, {1, 3}, false};
  const Figure f = ComparisonFigure("rod.theta", "rad", a, b, {0, 1e-8, -2e-8});
  ASSERT_EQ(f.panels.size(), 2u);
  EXPECT_EQ(f.panels[0].y_label, "rod.theta [rad]");
  ASSERT_EQ(f.panels[0].series.size(), 2u);
  EXPECT_TRUE(f.panels[0].series[1].dashed);
  EXPECT_EQ(f.panels[1].y_label, "A - B [rad]");
  ASSERT_EQ(f.panels[1].series.size(), 1u);
  EXPECT_EQ(f.panels[1].series[0].x, a.x);
  EXPECT_EQ(f.panels[1].series[0].y, (std::vector<double>{0, 1e-8, -2e-8}));
  EXPECT_EQ(f.x_label, "t [s]");
}

TEST(Plot, CompareDrawsTheDifferenceOfCurvesThatOverlap) {
  // Two runs 1e-6 apart in the mass: their rod.theta curves are one line at the figure's
  // resolution; the lower panel shows A - B in red, the upper one has no red.
  const std::string dir = apps_test::MakeTempDir();
  const std::string run = "simulate problems/pd-2b.yaml --set control.intervals=10 ";
  ASSERT_EQ(apps_test::RunDmoc(run + "--out '" + dir + "/a'").exit_code, 0);
  ASSERT_EQ(apps_test::RunDmoc(run + "--set parameters.m=10.00001 --out '" + dir + "/b'").exit_code,
            0);
  const apps_test::RunResult cmp = apps_test::RunDmoc("compare '" + dir + "/a' '" + dir +
                                                      "/b' --plot --columns rod.theta,pin.fx");
  ASSERT_EQ(cmp.exit_code, 0) << cmp.err;
  const Image image = ReadPng(dir + "/a/compare_rod.theta.png");
  ASSERT_EQ(image.height, 40 + 2 * 300);
  EXPECT_EQ(image.Count(0, 40 + 300, IsRed), 0);
  EXPECT_GT(image.Count(40 + 300, image.height, IsRed), 300);
  EXPECT_NE(apps_test::ReadFile(dir + "/a/compare_pin.fx.png"), "");
  const apps_test::RunResult pdf =
      apps_test::RunDmoc("compare '" + dir + "/a' '" + dir + "/b' --plot --columns u --format pdf");
  ASSERT_EQ(pdf.exit_code, 0) << pdf.err;
  EXPECT_EQ(apps_test::ReadFile(dir + "/a/compare_u.pdf").substr(0, 5), "%PDF-");
}

}  // namespace
}  // namespace apps
