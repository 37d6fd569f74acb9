#include "bench/harness/machine_info.h"

#include <unistd.h>

#include <cstdio>
#include <ctime>
#include <fstream>
#include <limits>
#include <sstream>
#include <thread>

#ifndef DMOC_BENCH_COMPILER
#define DMOC_BENCH_COMPILER "unknown"
#endif
#ifndef DMOC_BENCH_BUILD_TYPE
#define DMOC_BENCH_BUILD_TYPE "unknown"
#endif

namespace bench {
namespace {

// stdout of a shell command, trailing newline removed; *ok false when it failed.
std::string Capture(const std::string& command, bool* ok) {
  std::string out;
  FILE* pipe = popen((command + " 2>/dev/null").c_str(), "r");
  if (pipe == nullptr) {
    *ok = false;
    return out;
  }
  char buffer[4096];
  size_t n;
  while ((n = fread(buffer, 1, sizeof buffer, pipe)) > 0) out.append(buffer, n);
  *ok = pclose(pipe) == 0;
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
  return out;
}

std::string ShellQuote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string CpuModel() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) == 0) {
      const size_t colon = line.find(':');
      if (colon != std::string::npos) {
        size_t b = line.find_first_not_of(" \t", colon + 1);
        return b == std::string::npos ? "" : line.substr(b);
      }
    }
  }
  return "unknown";
}

double MemoryGb() {
  std::ifstream in("/proc/meminfo");
  std::string key;
  double kb = 0.0;
  while (in >> key) {
    if (key == "MemTotal:") {
      in >> kb;
      return kb / (1024.0 * 1024.0);
    }
    in.ignore(std::numeric_limits<std::streamsize>::max(), '\n');
  }
  return std::numeric_limits<double>::quiet_NaN();
}

}  // namespace

std::array<double, 3> LoadAverage() {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::array<double, 3> load{nan, nan, nan};
  std::ifstream in("/proc/loadavg");
  in >> load[0] >> load[1] >> load[2];
  return load;
}

std::string UtcNow() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buffer[32];
  std::strftime(buffer, sizeof buffer, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buffer;
}

nlohmann::json MachineInfo(const std::string& source_dir) {
  nlohmann::json m;
  m["cpu_model"] = CpuModel();
  m["cores"] = std::thread::hardware_concurrency();
  m["memory_gb"] = MemoryGb();
  m["compiler"] = std::string(DMOC_BENCH_COMPILER) + " (" + __VERSION__ + ")";
  m["build_type"] = DMOC_BENCH_BUILD_TYPE;
  char host[256] = {0};
  m["hostname"] = gethostname(host, sizeof host - 1) == 0 ? std::string(host) : "";
  m["date_utc"] = UtcNow();

  const std::string git = "git -C " + ShellQuote(source_dir);
  bool ok = false;
  const std::string revision = Capture(git + " rev-parse HEAD", &ok);
  if (ok) {
    m["git_revision"] = revision;
    bool status_ok = false;
    // Untracked files count too: the CMake globs compile every .cc in a folder.
    const std::string status = Capture(git + " status --porcelain", &status_ok);
    int files = 0;
    std::istringstream lines(status);
    std::string line;
    while (std::getline(lines, line)) files += !line.empty();
    m["git_dirty"] = status_ok ? nlohmann::json(files > 0) : nlohmann::json(nullptr);
    m["git_dirty_files"] = files;
  } else {
    m["git_revision"] = nullptr;
    m["git_dirty"] = nullptr;
    m["git_dirty_files"] = nullptr;
  }
  return m;
}

}  // namespace bench
