// Terminal constraints and a free final time under the lifted transcription
// (docs/lifted-transcription.md §9): PD-2c and PD-2d solved with
// `solver.transcription: collocation`, against the independent minimal-coordinate references
// (problems/reference/constrained_references.h) on the re-simulated control (IDAS): J and tf
// to 1e-5 relative, the equalities to 1e-8, the multipliers to 1e-3 relative; the
// free-final-time condition on the result; the kinds not transcribed are refused (exit 2).
#include <cmath>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "apps/loaded_problem.h"
#include "ocp/solve.h"
#include "problems/reference/constrained_references.h"
#include "tests/apps/run_dmoc.h"

namespace apps {
namespace {

using apps_test::MakeTempDir;
using apps_test::RunResult;
using apps_test::ReadFile;
using apps_test::RunDmoc;
using apps_test::WriteFile;

const std::string kDir = std::string(DMOC_SOURCE_DIR) + "/problems/";

TEST(CollocationConstraints, Pd2cMatchesTheReference) {
  const problems::ConstrainedReference* ref = problems::FindConstrainedReference("PD-2c");
  ASSERT_NE(ref, nullptr);
  LoadedProblem lp = LoadProblem(kDir + "pd-2c.yaml", {"solver.transcription=collocation"});
  ocp::SolverSummary s;
  ocp::Solution sol;
  ocp::Solve(lp.spec.solver.options, lp.problem, OutputTimes(lp), Eigen::VectorXd(), &s, &sol);
  ASSERT_TRUE(sol.ok) << sol.message;
  EXPECT_EQ(s.termination_type, ocp::TerminationType::kConverged) << s.message;
  EXPECT_NEAR(sol.cost, ref->J, 1e-5 * ref->J);
  ASSERT_EQ(s.constraints.size(), 2u);
  EXPECT_NEAR(s.constraints[0].value, -1.57, 1e-8);
  EXPECT_NEAR(s.constraints[1].value, 0.0, 1e-8);
  EXPECT_LE(s.max_constraint_violation, 1e-8);
  for (int k = 0; k < 2; ++k) {
    EXPECT_EQ(s.constraints[k].kind, "terminal");
    EXPECT_TRUE(s.constraints[k].active);
    EXPECT_NEAR(s.constraints[k].multiplier, ref->terminal_multiplier[k],
                1e-3 * std::abs(ref->terminal_multiplier[k]))
        << s.constraints[k].name;
  }
}

// An inequality that binds (theta(tf) <= -1.6 instead of = -1.57) ends on its bound with a
// positive multiplier; one that does not bind (>= -10) has multiplier 0 and changes nothing.
TEST(CollocationConstraints, InequalitiesAndRanges) {
  const std::string dir = MakeTempDir();
  std::string text = ReadFile(kDir + "pd-2c.yaml");
  const std::string anchor = "  omega_end: {terminal: rod.omega, equals: 0}\n";
  const size_t at = text.find(anchor);
  ASSERT_NE(at, std::string::npos);
  text.insert(at + anchor.size(), "  slack: {terminal: 'rod.x*rod.omega + rod.vy', lower: -10, "
                                  "upper: 10}\n");
  WriteFile(dir + "/pd-2c.yaml", text);
  LoadedProblem lp = LoadProblem(dir + "/pd-2c.yaml",
                                 {"solver.transcription=collocation", "control.intervals=40",
                                  "solver.integrator.rtol=1e-11", "solver.integrator.atol=1e-13",
                                  "constraints.theta_end={terminal: rod.theta, upper: -1.6}"});
  ocp::SolverSummary s;
  ocp::Solution sol;
  ocp::Solve(lp.spec.solver.options, lp.problem, OutputTimes(lp), Eigen::VectorXd(), &s, &sol);
  ASSERT_TRUE(sol.ok) << sol.message;
  EXPECT_EQ(s.termination_type, ocp::TerminationType::kConverged) << s.message;
  ASSERT_EQ(s.constraints.size(), 3u);
  EXPECT_NEAR(s.constraints[0].value, -1.6, 1e-8);
  EXPECT_GT(s.constraints[0].multiplier, 1.0);
  EXPECT_TRUE(s.constraints[0].active);
  EXPECT_NEAR(s.constraints[2].multiplier, 0.0, 1e-6);
  EXPECT_FALSE(s.constraints[2].active);
}

TEST(CollocationConstraints, Pd2dMatchesTheReferenceInJAndTf) {
  const problems::ConstrainedReference* ref = problems::FindConstrainedReference("PD-2d");
  ASSERT_NE(ref, nullptr);
  const std::string dir = MakeTempDir();
  const RunResult r = RunDmoc("solve '" + kDir + "pd-2d.yaml' --quiet --set "
                              "solver.transcription=collocation --out '" + dir + "/out'");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const nlohmann::json s = nlohmann::json::parse(ReadFile(dir + "/out/summary.json"));
  EXPECT_EQ(s["stop_reason"], "CONVERGENCE");
  const double j = s["J"].get<double>(), tf = s["tf"].get<double>();
  EXPECT_NEAR(j, ref->J, 1e-5 * ref->J);
  EXPECT_NEAR(tf, ref->tf, 1e-5 * ref->tf);
  const nlohmann::json& c = s["constraints"];
  ASSERT_EQ(c.size(), 2u);
  EXPECT_NEAR(c[0]["value"].get<double>(), -M_PI / 2 + 1.0, 1e-8);
  EXPECT_NEAR(c[1]["value"].get<double>(), 0.0, 1e-8);
  for (int k = 0; k < 2; ++k)
    EXPECT_NEAR(c[k]["multiplier"].get<double>(), ref->terminal_multiplier[k],
                1e-3 * std::abs(ref->terminal_multiplier[k]))
        << c[k]["name"];
  const nlohmann::json& h = s["free_final_time"];
  EXPECT_LT(h["relative_residual"].get<double>(), 1e-4) << h.dump();
  EXPECT_NEAR(h["H_tf"].get<double>(), -1.0, 1e-4 * j / tf);
  // The NLP's own tf and J beside the re-simulated ones.
  EXPECT_NEAR(s["collocation"]["nlp_cost"].get<double>(), j, 1e-6 * j) << s["collocation"].dump();
}

TEST(CollocationConstraints, WhatIsNotTranscribedIsRefused) {
  const std::string dir = MakeTempDir();
  // A terminal constraint using t with a free tf.
  RunResult r = RunDmoc("solve '" + kDir + "pd-2d.yaml' --quiet --set "
                        "solver.transcription=collocation --set "
                        "'constraints.theta_end={terminal: rod.theta - 0.01*t, equals: theta_d}' "
                        "--out '" + dir + "/a'");
  EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
  EXPECT_NE(r.err.find("theta_end"), std::string::npos) << r.err;
  // The mesh refinement with a free tf.
  r = RunDmoc("solve '" + kDir + "pd-2d.yaml' --quiet --set solver.transcription=collocation "
              "--set solver.collocation_refinement_tolerance=1e-7 --out '" + dir + "/b'");
  EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
  EXPECT_NE(r.err.find("collocation_refinement_tolerance"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace apps
