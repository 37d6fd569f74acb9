// dmoc reference answers the file's problem or refuses: an element of the file that the named
// minimal-coordinate model does not represent (a force element, an input of another type, a
// reaction body) is exit 2 with one line naming it, never the catalogue model's answer with
// exit 0. Every shipped file with a reference block still maps onto its model.
#include <string>

#include <gtest/gtest.h>

#include "apps/loaded_problem.h"
#include "apps/reference_builder.h"
#include "common/input_error.h"
#include "tests/apps/run_dmoc.h"

namespace apps_test {
namespace {

void ExpectRefused(const RunResult& r, const std::string& fragment) {
  EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
  EXPECT_EQ(CountLines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find(fragment), std::string::npos) << r.err;
}

// PD-2b with a torsional spring at the pin: the descriptor model has it, the pendulum reference
// would not (it answered J 4909.74 against the descriptor solve's 4091.58).
TEST(Reference, RefusesAForceElementTheModelDoesNotHave) {
  const std::string file = EditedCopy(
      "pd-2b.yaml", "inputs:\n",
      "forces:\n  spring: {type: torsional, body: rod, other: ground, stiffness: 50}\ninputs:\n");
  const std::string out = MakeTempDir() + "/out";
  const RunResult r = RunDmoc("reference '" + file + "' --quiet --out '" + out + "'");
  ExpectRefused(r, "pd-2b.yaml: forces.spring: the reference model has no force elements");
  EXPECT_TRUE(ReadFile(out + "/summary.json").empty());
}

// A force along x where the pendulum reference applies a torque.
TEST(Reference, RefusesAnInputOfAnotherType) {
  const std::string out = MakeTempDir() + "/out";
  const RunResult r = RunDmoc("reference problems/pd-2b.yaml --quiet --set inputs.u.type=force_x "
                              "--out '" + out + "'");
  ExpectRefused(r, "problems/pd-2b.yaml: inputs.u.type: must be 'torque'");
  EXPECT_TRUE(ReadFile(out + "/summary.json").empty());
}

// A relative elbow torque (u2 on link2, -u2 on link1) where the manipulator reference applies
// absolute torques.
TEST(Reference, RefusesAReactionBody) {
  const std::string file = EditedCopy("mp-3a.yaml", "u2: {type: torque, body: link2}",
                                      "u2: {type: torque, body: link2, reaction_body: link1}");
  const RunResult r = RunDmoc("reference '" + file + "' --quiet --out '" + MakeTempDir() + "'");
  ExpectRefused(r, "mp-3a.yaml: inputs.u2.reaction_body: the reference model's inputs act on "
                   "one body each");
}

TEST(Reference, RefusesAnExtraSpringOnTheSlidingMasses) {
  const std::string file = EditedCopy(
      "sm-1a.yaml", "inputs:\n", "  spring3: {type: spring, body: mass1, other: mass2, "
                                 "stiffness: 3}\ninputs:\n");
  const RunResult r = RunDmoc("reference '" + file + "' --quiet --out '" + MakeTempDir() + "'");
  ExpectRefused(r, "sm-1a.yaml: forces.spring3: the reference model has two springs");
}

TEST(Reference, RefusesAForceOnTheWrongMass) {
  const RunResult r = RunDmoc("reference problems/sm-1a.yaml --quiet --set inputs.u.body=mass2 "
                              "--out '" + MakeTempDir() + "'");
  ExpectRefused(r, "problems/sm-1a.yaml: inputs.u.body: must be 'mass1'");
}

// Every shipped file that names a reference model maps onto it unchanged.
TEST(Reference, EveryShippedFileMapsOntoItsModel) {
  for (const char* name : {"sm-1a", "sm-1b", "sm-1c", "pd-2a", "pd-2b", "mp-3a", "mp-3b", "ch-2",
                           "ch-4", "ch-8", "ch-16", "ch-32", "ch-64"}) {
    const std::string file = SourcePath(std::string("problems/") + name + ".yaml");
    try {
      const apps::LoadedProblem p = apps::LoadProblem(file, {});
      const problems::ReferenceProblem r = apps::BuildReferenceProblem(p);
      EXPECT_EQ(r.id, name);
    } catch (const common::InputError& e) {
      ADD_FAILURE() << name << ": " << e.what();
    }
  }
}

// And one of them still solves through the command (the sliding masses' and the chain's are
// run by commands_test).
TEST(Reference, TheShippedPendulumStillRuns) {
  const std::string out = MakeTempDir();
  const RunResult r = RunDmoc("reference problems/pd-2b.yaml --quiet --out '" + out + "'");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(ReadFile(out + "/summary.json").find("\"command\": \"reference\""), std::string::npos);
}

}  // namespace
}  // namespace apps_test
