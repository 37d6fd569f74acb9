// The PNG figures: tick placement, and a rendered file with the asked size and visible lines.
#include <cstdint>

#include <cairo.h>
#include <gtest/gtest.h>

#include "apps/plot.h"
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

}  // namespace
}  // namespace apps
