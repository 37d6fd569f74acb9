// The batch resume key holds the build identity (apps/build_identity.h): a row that a build of
// other code with the same project version finished is not taken for this build's, so its job
// runs again (with the version alone, a code change without a version bump kept stale rows).
#include <dirent.h>

#include <fstream>
#include <regex>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "apps/build_identity.h"
#include "tests/apps/run_dmoc.h"

namespace apps_test {
namespace {

// The one row DIR/jobs/<id>.json of a one-job batch.
std::string OnlyRowPath(const std::string& jobs_dir) {
  std::string found;
  DIR* d = ::opendir(jobs_dir.c_str());
  if (!d) return found;
  while (dirent* e = ::readdir(d)) {
    const std::string name = e->d_name;
    if (name.size() > 5 && name[0] != '.' && name.substr(name.size() - 5) == ".json")
      found = jobs_dir + "/" + name;
  }
  ::closedir(d);
  return found;
}

TEST(BatchBuildIdentity, IsSixteenHexDigits) {
  EXPECT_TRUE(std::regex_match(std::string(apps::BuildIdentity()), std::regex("[0-9a-f]{16}")))
      << apps::BuildIdentity();
}

TEST(BatchBuildIdentity, ARowOfAnotherBuildWithTheSameVersionRunsAgain) {
  const std::string dir = MakeTempDir();
  WriteFile(dir + "/jobs.txt", std::string(DMOC_SOURCE_DIR) +
                                   "/problems/pd-2a.yaml --command simulate "
                                   "--set control.intervals=4 --set control.initial_guess.u=1\n");
  const std::string batch = "batch '" + dir + "/jobs.txt' --jobs 1 --out '" + dir + "/out'";
  const RunResult first = RunDmoc(batch);
  ASSERT_EQ(first.exit_code, 0) << first.out << first.err;
  const std::string row_path = OnlyRowPath(dir + "/out/jobs");
  ASSERT_FALSE(row_path.empty());
  nlohmann::json row = nlohmann::json::parse(ReadFile(row_path));
  EXPECT_EQ(row["dmoc_version"], std::string(DMOC_VERSION) + "+" + apps::BuildIdentity());

  const RunResult same = RunDmoc(batch);
  ASSERT_EQ(same.exit_code, 0) << same.out << same.err;
  EXPECT_NE(same.out.find("1 already finished (skipped)"), std::string::npos) << same.out;

  // The row as a build of other code with the same project version wrote it.
  row["dmoc_version"] = std::string(DMOC_VERSION) + "+0123456789abcdef";
  std::ofstream(row_path) << row.dump();
  const RunResult again = RunDmoc(batch);
  ASSERT_EQ(again.exit_code, 0) << again.out << again.err;
  EXPECT_EQ(again.out.find("already finished"), std::string::npos) << again.out;
  row = nlohmann::json::parse(ReadFile(row_path));
  EXPECT_EQ(row["dmoc_version"], std::string(DMOC_VERSION) + "+" + apps::BuildIdentity());
}

}  // namespace
}  // namespace apps_test
