// Running the dmoc binary from a test: its exit code and everything it printed.
#pragma once

#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace apps_test {

struct RunResult {
  int exit_code = -1;
  std::string out;  // stdout
  std::string err;  // stderr
};

// A fresh directory for one test.
inline std::string MakeTempDir() {
  std::string pattern = ::testing::TempDir() + "/dmoc_test_XXXXXX";
  std::vector<char> name(pattern.begin(), pattern.end());
  name.push_back('\0');
  if (!::mkdtemp(name.data())) return {};
  return name.data();
}

inline std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

inline void WriteFile(const std::string& path, const std::string& content) {
  std::ofstream(path) << content;
}

// `relative` inside the source tree.
inline std::string SourcePath(const std::string& relative) {
  return std::string(DMOC_SOURCE_DIR) + "/" + relative;
}

// `file` from problems/ with `from` replaced by `to` (which must occur), written to a new
// directory; returns the copy's path.
inline std::string EditedCopy(const std::string& file, const std::string& from,
                              const std::string& to) {
  std::string text = ReadFile(SourcePath("problems/" + file));
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  const std::string path = MakeTempDir() + "/" + file;
  WriteFile(path, text);
  return path;
}

// Runs `DMOC_BINARY args` in `dir` (the source tree when empty), capturing stdout and stderr.
inline RunResult RunDmoc(const std::string& args, const std::string& dir = "") {
  const std::string tmp = MakeTempDir();
  const std::string out = tmp + "/stdout", err = tmp + "/stderr";
  const std::string cd = "cd '" + (dir.empty() ? std::string(DMOC_SOURCE_DIR) : dir) + "' && ";
  const std::string command =
      cd + "'" + std::string(DMOC_BINARY) + "' " + args + " >'" + out + "' 2>'" + err + "'";
  const int status = std::system(command.c_str());
  RunResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = ReadFile(out);
  r.err = ReadFile(err);
  return r;
}

inline int CountLines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

}  // namespace apps_test
