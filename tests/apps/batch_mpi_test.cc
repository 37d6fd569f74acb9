// dmoc batch under mpirun (2 ranks, as root and oversubscribed as CI runs it): the same
// results.csv rows as the one-machine batch but for host, rank and times; a rank killed with
// SIGKILL half-way, then the batch re-run: every job listed once, the rows finished before the
// kill kept as they were (not run again). Skipped, saying why, when mpirun or dmoc's MPI is
// missing.
#include <dirent.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <map>
#include <thread>

#include <gtest/gtest.h>

#include "tests/apps/batch_results.h"
#include "tests/apps/run_dmoc.h"

namespace apps_test {
namespace {

// mpirun's path, or "" when it is not on PATH.
std::string Mpirun() {
  const char* path = std::getenv("PATH");
  std::istringstream dirs(path ? path : "");
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    const std::string candidate = dir + "/mpirun";
    if (!dir.empty() && ::access(candidate.c_str(), X_OK) == 0) return candidate;
  }
  return "";
}

#define SKIP_WITHOUT_MPI()                                                              \
  do {                                                                                  \
    if (!kDmocHasMpi) GTEST_SKIP() << "dmoc was built without MPI (DMOC_MPI=OFF)";     \
    if (Mpirun().empty()) GTEST_SKIP() << "mpirun not found (Debian: openmpi-bin)";   \
  } while (0)

#ifdef DMOC_HAVE_MPI
constexpr bool kDmocHasMpi = true;
#else
constexpr bool kDmocHasMpi = false;
#endif

const std::vector<std::string> kMpirunFlags = {"--allow-run-as-root", "--oversubscribe", "-n", "2"};

std::string MpiBatch(const std::string& dir, const std::string& out) {
  std::string command = "'" + Mpirun() + "'";
  for (const std::string& f : kMpirunFlags) command += " " + f;
  return command + " '" + DMOC_BINARY + "' batch '" + dir + "/m.yaml' --jobs 1 --out '" + out + "'";
}

// Runs a shell command in the source tree: exit code, stdout, stderr.
RunResult Shell(const std::string& command) {
  const std::string tmp = MakeTempDir();
  const int status = std::system(("cd '" + std::string(DMOC_SOURCE_DIR) + "' && " + command +
                                  " >'" + tmp + "/out' 2>'" + tmp + "/err'").c_str());
  RunResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = ReadFile(tmp + "/out");
  r.err = ReadFile(tmp + "/err");
  return r;
}

std::string ManifestDir() {
  const std::string dir = MakeTempDir();
  EXPECT_EQ(::symlink((std::string(DMOC_SOURCE_DIR) + "/problems").c_str(),
                      (dir + "/problems").c_str()), 0);
  WriteFile(dir + "/m.yaml", BatchTestManifest());
  return dir;
}

TEST(BatchMpi, TwoRanksGiveTheOneMachineResults) {
  SKIP_WITHOUT_MPI();
  const std::string dir = ManifestDir();
  const RunResult one = RunDmoc("batch '" + dir + "/m.yaml' --jobs 2 --out '" + dir + "/one'");
  ASSERT_EQ(one.exit_code, 0) << one.out << one.err;
  const RunResult mpi = Shell(MpiBatch(dir, dir + "/mpi"));
  ASSERT_EQ(mpi.exit_code, 0) << mpi.out << mpi.err;
  EXPECT_NE(mpi.out.find("20 jobs on 2 ranks x 1 threads"), std::string::npos) << mpi.out;
  const BatchResults a = ReadBatchResults(dir + "/one/results.csv");
  const BatchResults b = ReadBatchResults(dir + "/mpi/results.csv");
  EXPECT_EQ(a.header, b.header);
  ASSERT_EQ(static_cast<int>(b.rows.size()), kBatchTestJobs);
  EXPECT_EQ(a.Results(), b.Results());
  // Both ranks ran jobs, and each job's outputs are in its directory.
  std::map<std::string, int> per_rank;
  for (int id = 1; id <= kBatchTestJobs; ++id) {
    ++per_rank[b.Cell(id, "rank")];
    EXPECT_EQ(b.Cell(id, "status"), "ok") << "job " << id;
    char name[32];
    std::snprintf(name, sizeof name, "/mpi/jobs/%04d/summary.json", id);
    EXPECT_FALSE(ReadFile(dir + name).empty()) << name;
  }
  EXPECT_GT(per_rank["0"], 0);
  EXPECT_GT(per_rank["1"], 0);
  EXPECT_EQ(per_rank["0"] + per_rank["1"], kBatchTestJobs);
}

// The pid of the child of `parent` whose environment has OMPI_COMM_WORLD_RANK=<rank>, or -1.
pid_t RankPid(pid_t parent, int rank) {
  DIR* proc = ::opendir("/proc");
  if (!proc) return -1;
  pid_t found = -1;
  const std::string wanted = "OMPI_COMM_WORLD_RANK=" + std::to_string(rank);
  while (dirent* e = ::readdir(proc)) {
    const pid_t pid = std::atoi(e->d_name);
    if (pid <= 0) continue;
    const std::string stat = ReadFile("/proc/" + std::to_string(pid) + "/stat");
    const size_t close = stat.rfind(')');
    if (close == std::string::npos) continue;
    std::istringstream fields(stat.substr(close + 2));
    std::string state;
    pid_t ppid = 0;
    fields >> state >> ppid;
    if (ppid != parent) continue;
    const std::string env = ReadFile("/proc/" + std::to_string(pid) + "/environ");
    if (env.find(wanted + '\0') != std::string::npos) found = pid;
  }
  ::closedir(proc);
  return found;
}

std::map<int, std::string> RowFiles(const std::string& jobs_dir) {
  std::map<int, std::string> rows;
  for (int id = 1; id <= kBatchTestJobs; ++id) {
    char name[32];
    std::snprintf(name, sizeof name, "/%04d.json", id);
    const std::string row = ReadFile(jobs_dir + name);
    if (!row.empty()) rows[id] = row;
  }
  return rows;
}

TEST(BatchMpi, AKilledRankLosesNothingAndRepeatsNothing) {
  SKIP_WITHOUT_MPI();
  const std::string dir = ManifestDir();
  const std::string out = dir + "/out";
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ::freopen("/dev/null", "w", stdout);
    ::freopen("/dev/null", "w", stderr);
    const std::string mpirun = Mpirun(), manifest = dir + "/m.yaml";
    std::vector<const char*> argv = {mpirun.c_str()};
    for (const std::string& f : kMpirunFlags) argv.push_back(f.c_str());
    for (const char* a : {DMOC_BINARY, "batch", manifest.c_str(), "--jobs", "1", "--out", out.c_str()})
      argv.push_back(a);
    argv.push_back(nullptr);
    ::execv(mpirun.c_str(), const_cast<char* const*>(argv.data()));
    ::_exit(127);
  }
  // Kill rank 1 once half of the jobs have their row, rank 1 among their runners. No wall-clock
  // bound: the loop ends then or when the batch exits (a hung batch is ctest's timeout).
  int status = 0;
  bool exited = false;
  for (;;) {
    const BatchResults listed = ReadBatchResults(out + "/results.csv");
    bool rank1 = false;
    for (const auto& row : listed.rows) rank1 = rank1 || listed.Cell(row.first, "rank") == "1";
    if (rank1 && static_cast<int>(listed.rows.size()) >= kBatchTestJobs / 2) break;
    if (::waitpid(pid, &status, WNOHANG) == pid) {
      exited = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  ASSERT_FALSE(exited) << "the batch ended before it could be killed";
  const pid_t rank1 = RankPid(pid, 1);
  ASSERT_GT(rank1, 0) << "no rank 1 among mpirun's children";
  ASSERT_EQ(::kill(rank1, SIGKILL), 0);
  // mpirun ends the job once a rank died.
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  EXPECT_FALSE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "mpirun reported success";
  const std::map<int, std::string> before = RowFiles(out + "/jobs");
  EXPECT_GE(static_cast<int>(before.size()), kBatchTestJobs / 2);
  EXPECT_LT(static_cast<int>(before.size()), kBatchTestJobs) << "the kill came too late";

  const RunResult again = Shell(MpiBatch(dir, out));
  ASSERT_EQ(again.exit_code, 0) << again.out << again.err;
  EXPECT_NE(again.out.find(std::to_string(before.size()) + " already finished (skipped)"),
            std::string::npos) << again.out;
  const BatchResults after = ReadBatchResults(out + "/results.csv");
  ASSERT_EQ(static_cast<int>(after.rows.size()), kBatchTestJobs);
  for (int id = 1; id <= kBatchTestJobs; ++id) {
    EXPECT_EQ(after.rows.count(id), 1u) << "job " << id;
    EXPECT_EQ(after.Cell(id, "status"), "ok") << "job " << id;
  }
  // What finished before the kill was not run again: its row is byte for byte the same.
  const std::map<int, std::string> now = RowFiles(out + "/jobs");
  for (const auto& [id, row] : before) EXPECT_EQ(now.at(id), row) << "job " << id;
  EXPECT_EQ(static_cast<int>(now.size()), kBatchTestJobs);
}

}  // namespace
}  // namespace apps_test
