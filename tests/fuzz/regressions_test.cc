// Replays every file under tests/fuzz/regressions/<target>/ (inputs the fuzzers once crashed
// on, kept after the fix) and the seeds through the fuzz entry points, in the normal build: each
// must be accepted or rejected with an input error (fuzz_entries.h), never crash or throw
// anything else.
#include <dirent.h>

#include <algorithm>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "common/input_error.h"
#include "tests/fuzz/fuzz_entries.h"

namespace fuzz {
namespace {

const std::string kSource = DMOC_SOURCE_DIR;

std::vector<std::string> FilesIn(const std::string& dir, const std::string& suffix = "") {
  std::vector<std::string> out;
  DIR* d = ::opendir(dir.c_str());
  if (!d) return out;
  while (dirent* e = ::readdir(d)) {
    const std::string name = e->d_name;
    if (name[0] == '.' || name.size() < suffix.size() ||
        name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0) {
      continue;
    }
    out.push_back(dir + "/" + name);
  }
  ::closedir(d);
  std::sort(out.begin(), out.end());
  return out;
}

std::string Read(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Every input of the target's regression and seed folders through RunOne; an escaping
// exception fails the test with the file's name.
int ReplayFolder(const std::string& target, void (*entry)(const std::string&)) {
  int count = 0;
  for (const char* kind : {"regressions", "seeds"}) {
    for (const std::string& file : FilesIn(kSource + "/tests/fuzz/" + kind + "/" + target)) {
      const std::string data = Read(file);
      EXPECT_NO_THROW(RunOne(entry, reinterpret_cast<const unsigned char*>(data.data()),
                             data.size()))
          << file;
      ++count;
    }
  }
  return count;
}

TEST(FuzzRegressions, ProblemFile) {
  ReplayFolder("problem_file", &ProblemFileInput);
  // The seed corpus of this target: the shipped problems, which must load (design files, with
  // a top-level design: key, are read by dmoc design instead).
  const std::vector<std::string> shipped = FilesIn(kSource + "/problems", ".yaml");
  ASSERT_FALSE(shipped.empty());
  for (const std::string& file : shipped) {
    const std::string text = Read(file);
    if (text.rfind("design:", 0) == 0 || text.find("\ndesign:") != std::string::npos) continue;
    EXPECT_NO_THROW(ProblemFileInput(text)) << file;
  }
}

TEST(FuzzRegressions, Expression) { EXPECT_GT(ReplayFolder("expression", &ExpressionInput), 0); }

TEST(FuzzRegressions, BatchManifest) {
  EXPECT_GT(ReplayFolder("batch_manifest", &BatchManifestInput), 0);
}

TEST(FuzzRegressions, ControlsCsv) {
  EXPECT_GT(ReplayFolder("controls_csv", &ControlsCsvInput), 0);
}

// The "#set " lines of a problem-file input are --set overrides.
TEST(FuzzEntries, SetLinesAreOverrides) {
  const std::string pd2b = Read(kSource + "/problems/pd-2b.yaml");
  EXPECT_NO_THROW(ProblemFileInput(pd2b + "#set parameters.m=5\n"));
  EXPECT_THROW(ProblemFileInput(pd2b + "#set parameters.m=-5\n"), common::InputError);
}

}  // namespace
}  // namespace fuzz
