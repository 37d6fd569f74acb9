// Co-design (docs/free-time-and-codesign.md): MP-3d, MP-3b plus a torsional spring of stiffness
// k in [0, 200] N m/rad between the ground and link1, k optimised with the control. At k = 0 it
// is MP-3b; the solve (about 30 s of CPU) moves k into the interior and lowers J well below
// MP-3b's optimum.
#include <cmath>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "problems/reference/constrained_references.h"
#include "tests/apps/run_dmoc.h"

namespace apps_test {
namespace {

nlohmann::json Summary(const std::string& dir) {
  return nlohmann::json::parse(ReadFile(dir + "/summary.json"));
}

// MP-3b's optimum (docs/catalogue.md, the minimal-coordinate reference).
constexpr double kMp3bCost = 92.14757073;

TEST(Codesign, Mp3dAtItsStartIsMp3b) {
  const std::string dir = MakeTempDir();
  const RunResult d = RunDmoc("simulate problems/mp-3d.yaml --set control.intervals=20 --out '" +
                              dir + "/d'");
  const RunResult b = RunDmoc("simulate problems/mp-3b.yaml --set control.intervals=20 "
                              "--set solver.integrator.rtol=1e-10 --set solver.integrator.atol=1e-12 "
                              "--out '" + dir + "/b'");
  ASSERT_EQ(d.exit_code, 0) << d.err;
  ASSERT_EQ(b.exit_code, 0) << b.err;
  EXPECT_DOUBLE_EQ(Summary(dir + "/d")["J"].get<double>(), Summary(dir + "/b")["J"].get<double>());
}

TEST(Codesign, Mp3dSolvesForTheStiffnessAndTheControl) {
  const std::string dir = MakeTempDir();
  const RunResult r = RunDmoc("solve problems/mp-3d.yaml --quiet --out '" + dir + "'");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const nlohmann::json s = Summary(dir);
  EXPECT_EQ(s["stop_reason"], "CONVERGENCE");
  const double k = s["variables"]["k"].get<double>(), j = s["J"].get<double>();
  // Interior: neither bound holds it, so dJ/dk = 0 there; the spring carries part of the
  // weight the torques held in MP-3b.
  EXPECT_GT(k, 1.0);
  EXPECT_LT(k, 199.0);
  EXPECT_LT(j, 0.6 * kMp3bCost);
  // Acceptance: J and k within 1e-5 relative of the independent minimal-coordinate collocation
  // reference (docs/catalogue.md §7; measured 4e-10 and 6e-8).
  const problems::ConstrainedReference* ref = problems::FindConstrainedReference("MP-3d");
  ASSERT_NE(ref, nullptr);
  EXPECT_NEAR(j, ref->J, 1e-5 * ref->J);
  EXPECT_NEAR(k, ref->k, 1e-5 * ref->k);
}

}  // namespace
}  // namespace apps_test
