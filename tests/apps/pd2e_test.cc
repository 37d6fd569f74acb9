// PD-2e (problems/pd-2e.yaml: PD-2d's minimum-time swing with |pin force| <= 120 N, a path
// constraint with a free tf; docs/constrained-control.md §8) solved by `dmoc solve` against the
// file's own independent collocation reference (`dmoc reference`). Labelled slow: the solve is
// about a minute of CPU (one backward solve per grid point per IPOPT iteration).
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/apps/run_dmoc.h"

namespace apps_test {
namespace {

// The largest of sqrt(pin.fx^2 + pin.fy^2) over trajectory.csv's rows.
double LargestPinForce(const std::string& csv) {
  const std::string text = ReadFile(csv);
  std::vector<std::string> names;
  double largest = 0.0;
  size_t begin = 0;
  int fx = -1, fy = -1;
  while (begin < text.size()) {
    size_t end = text.find('\n', begin);
    if (end == std::string::npos) end = text.size();
    const std::string line = text.substr(begin, end - begin);
    begin = end + 1;
    if (line.empty()) continue;
    std::vector<std::string> cells;
    for (size_t at = 0;;) {
      const size_t comma = line.find(',', at);
      cells.push_back(line.substr(at, comma == std::string::npos ? std::string::npos : comma - at));
      if (comma == std::string::npos) break;
      at = comma + 1;
    }
    if (fx < 0) {
      for (size_t k = 0; k < cells.size(); ++k) {
        if (cells[k] == "pin.fx") fx = static_cast<int>(k);
        if (cells[k] == "pin.fy") fy = static_cast<int>(k);
      }
      EXPECT_GE(fx, 0);
      EXPECT_GE(fy, 0);
      if (fx < 0 || fy < 0) return NAN;
      continue;
    }
    largest = std::max(largest, std::hypot(std::stod(cells[fx]), std::stod(cells[fy])));
  }
  return largest;
}

// J and tf, the terminal equalities, the force at the grid points and on the output grid (161
// points: between the 81 grid points the constraint is not imposed), the path multiplier
// (the sum over the grid against the reference's density integral), against the reference
// (Radau collocation in minimal coordinates, the bound at every collocation point, 320
// intervals). Measured: J 5.8e-6 and tf 6.2e-5 relative above the reference's (the control's 40
// spline intervals), the force 1.1e-4 F_max over between grid points, the multiplier 0.19 %.
TEST(Pd2e, MeetsTheCollocationReference) {
  const std::string file = std::string(DMOC_SOURCE_DIR) + "/problems/pd-2e.yaml";
  const std::string dir = MakeTempDir();
  const RunResult ref = RunDmoc("reference '" + file + "' --quiet --out '" + dir + "/ref'");
  ASSERT_EQ(ref.exit_code, 0) << ref.out << ref.err;
  const RunResult r = RunDmoc("solve '" + file + "' --quiet --out '" + dir + "/out'");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const nlohmann::json s = nlohmann::json::parse(ReadFile(dir + "/out/summary.json"));
  const nlohmann::json e = nlohmann::json::parse(ReadFile(dir + "/ref/summary.json"));
  EXPECT_EQ(s["stop_reason"], "CONVERGENCE");
  const double j = s["J"].get<double>(), j_ref = e["J"].get<double>();
  EXPECT_NEAR(j, j_ref, 1e-5 * j_ref);
  EXPECT_NEAR(s["tf"].get<double>(), e["tf"].get<double>(), 1e-4 * e["tf"].get<double>());
  const nlohmann::json& c = s["constraints"];
  ASSERT_EQ(c.size(), 3u);
  EXPECT_NEAR(c[0]["value"].get<double>(), -M_PI / 2 + 1.0, 1e-8);
  EXPECT_NEAR(c[1]["value"].get<double>(), 0.0, 1e-8);
  EXPECT_EQ(c[2]["kind"], "path");
  EXPECT_EQ(c[2]["grid_points"].get<int>(), 81);
  EXPECT_LE(c[2]["value"].get<double>(), 120.0 * (1.0 + 1e-8));
  EXPECT_NEAR(c[2]["multiplier"].get<double>(), e["constraints"][2]["multiplier"].get<double>(),
              1e-2 * e["constraints"][2]["multiplier"].get<double>());
  EXPECT_LE(LargestPinForce(dir + "/out/trajectory.csv"), 120.0 * (1.0 + 2e-4));
  EXPECT_NE(s["message"].get<std::string>().find("not checked"), std::string::npos)
      << s["message"];
}

}  // namespace
}  // namespace apps_test
