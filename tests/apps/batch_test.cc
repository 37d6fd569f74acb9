// dmoc batch through the binary: a parameter grid of >= 200 jobs killed with SIGKILL half-way
// and re-run lists every job exactly once; a failing job is reported and the others go on.
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <dirent.h>
#include <map>
#include <sstream>
#include <thread>

#include <gtest/gtest.h>

#include "tests/apps/run_dmoc.h"

namespace apps_test {
namespace {

// Finished jobs: the rows DIR/jobs/<id>.json.
int CountRows(const std::string& jobs_dir) {
  DIR* d = ::opendir(jobs_dir.c_str());
  if (!d) return 0;
  int n = 0;
  while (dirent* e = ::readdir(d)) {
    const std::string name = e->d_name;
    n += name.size() > 5 && name[0] != '.' && name.substr(name.size() - 5) == ".json";
  }
  ::closedir(d);
  return n;
}

// Job id -> status column of results.csv.
std::multimap<int, std::string> ReadResults(const std::string& path, std::string* header) {
  std::istringstream in(ReadFile(path));
  std::string line;
  std::getline(in, *header);
  std::multimap<int, std::string> rows;
  while (std::getline(in, line)) {
    // job,file,command,overrides,status,... : the overrides hold no commas here.
    std::vector<std::string> cells;
    std::string cell;
    std::istringstream s(line);
    while (std::getline(s, cell, ',')) cells.push_back(cell);
    if (cells.size() >= 5) rows.emplace(std::stoi(cells[0]), cells[4]);
  }
  return rows;
}

// 15 x 14 = 210 cheap forward simulations (sliding masses on a 4-interval grid).
const char* const kGridManifest = R"(defaults:
  command: simulate
  set: {control.intervals: 4, solver.integrator.rtol: 1e-6, solver.integrator.atol: 1e-8}
jobs:
  - file: problems/sm-1c.yaml
    grid:
      parameters.m1: [0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0, 1.1, 1.2, 1.3, 1.4, 1.5, 1.6, 1.7]
      horizon.tf: [0.5, 0.6, 0.7, 0.8, 0.9, 1.0, 1.1, 1.2, 1.3, 1.4, 1.5, 1.6, 1.7, 1.8]
)";
constexpr int kGridJobs = 210;

// Starts `dmoc batch` on kGridManifest in a new directory (its problems/ linked in) and sends it
// SIGKILL once `rows` jobs have their row; returns the directory. No wall-clock bound: the loop
// ends when the rows are there or the batch exits (a hung batch is ctest's timeout), so a slow
// or busy machine only makes the test take longer.
std::string KillGridBatchAfter(int rows) {
  const std::string dir = MakeTempDir();
  // The manifest's relative paths are relative to the manifest: link the problems in.
  EXPECT_EQ(::symlink((std::string(DMOC_SOURCE_DIR) + "/problems").c_str(),
                      (dir + "/problems").c_str()), 0);
  WriteFile(dir + "/grid.yaml", kGridManifest);
  const std::string out = dir + "/out";
  const pid_t pid = ::fork();
  EXPECT_GE(pid, 0);
  if (pid < 0) return dir;
  if (pid == 0) {
    ::freopen("/dev/null", "w", stdout);
    ::freopen("/dev/null", "w", stderr);
    ::execl(DMOC_BINARY, DMOC_BINARY, "batch", (dir + "/grid.yaml").c_str(), "--jobs", "2",
            "--out", out.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  int status = 0;
  bool exited = false;
  while (CountRows(out + "/jobs") < rows) {
    if (::waitpid(pid, &status, WNOHANG) == pid) {
      exited = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  EXPECT_FALSE(exited) << "the batch ended before it could be killed";
  if (!exited) {
    EXPECT_EQ(::kill(pid, SIGKILL), 0);
    EXPECT_EQ(::waitpid(pid, &status, 0), pid);
    EXPECT_TRUE(WIFSIGNALED(status));
  }
  return dir;
}

TEST(Batch, KilledHalfWayResumesWithEveryJobOnce) {
  const std::string dir = KillGridBatchAfter(kGridJobs / 2);
  if (::testing::Test::HasFailure()) return;
  const std::string out = dir + "/out";
  const int finished = CountRows(out + "/jobs");
  EXPECT_GE(finished, kGridJobs / 2);
  EXPECT_LT(finished, kGridJobs) << "the kill came too late to test a resume";

  const RunResult again = RunDmoc("batch '" + dir + "/grid.yaml' --jobs 2 --out '" + out + "'");
  EXPECT_EQ(again.exit_code, 0) << again.out << again.err;
  // It skipped what was finished before the kill (and not fewer).
  const size_t at = again.out.find("already finished (skipped)");
  ASSERT_NE(at, std::string::npos) << again.out;
  const size_t comma = again.out.rfind(", ", at);
  EXPECT_GE(std::stoi(again.out.substr(comma + 2)), finished);

  // No temporary file of the killed run is left.
  for (const std::string& d : {out, out + "/jobs"}) {
    DIR* dir_handle = ::opendir(d.c_str());
    ASSERT_NE(dir_handle, nullptr);
    while (dirent* e = ::readdir(dir_handle)) {
      EXPECT_EQ(std::string(e->d_name).find(".tmp."), std::string::npos) << e->d_name;
    }
    ::closedir(dir_handle);
  }

  std::string header;
  const std::multimap<int, std::string> rows = ReadResults(out + "/results.csv", &header);
  EXPECT_EQ(header, "job,file,command,overrides,status,J,iterations,wall_seconds,error,host,rank");
  EXPECT_EQ(static_cast<int>(rows.size()), kGridJobs);
  for (int id = 1; id <= kGridJobs; ++id) {
    EXPECT_EQ(rows.count(id), 1u) << "job " << id;
    const auto it = rows.find(id);
    if (it != rows.end()) {
      EXPECT_EQ(it->second, "ok") << "job " << id;
    }
  }
}

TEST(Batch, AFailingJobIsReportedAndTheOthersRun) {
  const std::string dir = MakeTempDir();
  const std::string problems = std::string(DMOC_SOURCE_DIR) + "/problems";
  WriteFile(dir + "/jobs.txt",
            "# one job per line\n" + problems + "/sm-1a.yaml --command simulate --set control.intervals=4\n" +
                problems + "/sm-1a.yaml --command simulate --set bodies.mass1.mass=-1\n" +
                problems + "/pd-2a.yaml --command simulate --set control.intervals=4\n");
  const RunResult r = RunDmoc("batch '" + dir + "/jobs.txt' --jobs 2 --out '" + dir + "/out'");
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_NE(r.err.find("bodies.mass1.mass: must be positive, got -1"), std::string::npos) << r.err;
  const std::string csv = ReadFile(dir + "/out/results.csv");
  std::string header;
  const std::multimap<int, std::string> rows = ReadResults(dir + "/out/results.csv", &header);
  ASSERT_EQ(rows.size(), 3u) << csv;
  EXPECT_EQ(rows.find(1)->second, "ok");
  EXPECT_EQ(rows.find(2)->second, "failed");
  EXPECT_EQ(rows.find(3)->second, "ok");
  EXPECT_NE(csv.find("must be positive, got -1"), std::string::npos) << csv;
  EXPECT_FALSE(ReadFile(dir + "/out/jobs/0001/summary.json").empty());
  EXPECT_TRUE(ReadFile(dir + "/out/jobs/0002/summary.json").empty());
}

// Finish time of a job's row file.
double RowTime(const std::string& path) {
  struct stat st;
  if (::stat(path.c_str(), &st) != 0) return -1.0;
  return st.st_mtim.tv_sec + 1e-9 * st.st_mtim.tv_nsec;
}

TEST(Batch, LargestJobsStartFirst) {
  // On one thread the chain (12 coordinates + 8 multipliers) runs before the sliding masses
  // listed before it, and the pendulum (3 + 2) last; results.csv keeps manifest order.
  const std::string dir = MakeTempDir();
  const std::string problems = std::string(DMOC_SOURCE_DIR) + "/problems";
  WriteFile(dir + "/jobs.txt",
            problems + "/sm-1c.yaml --command simulate --set control.intervals=4\n" +
                problems + "/ch-4.yaml --command simulate --set control.intervals=4\n" +
                problems + "/pd-2a.yaml --command simulate --set control.intervals=4\n");
  const RunResult r = RunDmoc("batch '" + dir + "/jobs.txt' --jobs 1 --out '" + dir + "/out'");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const double sm = RowTime(dir + "/out/jobs/0001.json");
  const double ch = RowTime(dir + "/out/jobs/0002.json");
  const double pd = RowTime(dir + "/out/jobs/0003.json");
  ASSERT_GT(sm, 0.0);
  EXPECT_LT(ch, sm);
  EXPECT_LT(sm, pd);
  std::string header;
  const std::multimap<int, std::string> rows = ReadResults(dir + "/out/results.csv", &header);
  ASSERT_EQ(rows.size(), 3u);
  int expected = 1;
  for (const auto& row : rows) EXPECT_EQ(row.first, expected++);
  const std::string csv = ReadFile(dir + "/out/results.csv");
  EXPECT_LT(csv.find("sm-1c.yaml"), csv.find("ch-4.yaml")) << csv;
}

// The J column of results.csv for job `id` (empty when the row or the value is missing).
std::string ResultJ(const std::string& csv_path, int id) {
  std::istringstream in(ReadFile(csv_path));
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::string cell;
    std::istringstream s(line);
    while (std::getline(s, cell, ',')) cells.push_back(cell);
    if (cells.size() >= 6 && std::stoi(cells[0]) == id) return cells[5];
  }
  return "";
}

// The re-run keys on the problem's content: after the file changed, the job runs again and
// results.csv has the new J (it used to skip every job and keep the old J). A change of a
// comment only is no change.
TEST(Batch, AChangedProblemFileRunsAgain) {
  const std::string dir = MakeTempDir();
  const std::string original = ReadFile(std::string(DMOC_SOURCE_DIR) + "/problems/pd-2a.yaml");
  WriteFile(dir + "/p.yaml", original);
  WriteFile(dir + "/jobs.txt", "p.yaml --command simulate --set control.intervals=4 "
                               "--set control.initial_guess.u=1\n");
  const std::string batch = "batch '" + dir + "/jobs.txt' --jobs 1 --out '" + dir + "/out'";
  const RunResult first = RunDmoc(batch);
  ASSERT_EQ(first.exit_code, 0) << first.out << first.err;
  const std::string j_before = ResultJ(dir + "/out/results.csv", 1);
  // PD-2a's J = 1/2 int u^2 dt over [0, 1] with u = 1.
  EXPECT_NEAR(std::stod(j_before), 0.5, 1e-9);

  WriteFile(dir + "/p.yaml", original + "# a comment\n");
  const RunResult same = RunDmoc(batch);
  ASSERT_EQ(same.exit_code, 0) << same.out << same.err;
  EXPECT_NE(same.out.find("1 already finished (skipped)"), std::string::npos) << same.out;

  const size_t at = original.find("tf: 1}");
  ASSERT_NE(at, std::string::npos);
  std::string changed = original;
  changed.replace(at, 6, "tf: 2}");
  WriteFile(dir + "/p.yaml", changed);
  const RunResult again = RunDmoc(batch);
  ASSERT_EQ(again.exit_code, 0) << again.out << again.err;
  EXPECT_EQ(again.out.find("already finished"), std::string::npos) << again.out;
  EXPECT_NEAR(std::stod(ResultJ(dir + "/out/results.csv", 1)), 1.0, 1e-9);  // over [0, 2]
}

// The same with repeated entries and an override of a generated entry (bodies.link2 exists
// only after the expansion): the key is the expanded problem's, so a change of the template's
// parameters still runs the job again.
TEST(Batch, AChangedRepeatedFileRunsAgain) {
  const std::string dir = MakeTempDir();
  const std::string original = ReadFile(std::string(DMOC_SOURCE_DIR) + "/problems/ch-2.yaml");
  WriteFile(dir + "/c.yaml", original);
  WriteFile(dir + "/jobs.txt", "c.yaml --command simulate --set control.intervals=4 "
                               "--set bodies.link2.mass=2\n");
  const std::string batch = "batch '" + dir + "/jobs.txt' --jobs 1 --out '" + dir + "/out'";
  const RunResult first = RunDmoc(batch);
  ASSERT_EQ(first.exit_code, 0) << first.out << first.err;
  const std::string j_before = ResultJ(dir + "/out/results.csv", 1);
  const size_t at = original.find("l: 0.25");
  ASSERT_NE(at, std::string::npos);
  std::string changed = original;
  changed.replace(at, 7, "l: 0.30");
  WriteFile(dir + "/c.yaml", changed);
  const RunResult again = RunDmoc(batch);
  ASSERT_EQ(again.exit_code, 0) << again.out << again.err;
  EXPECT_EQ(again.out.find("already finished"), std::string::npos) << again.out;
  EXPECT_NE(ResultJ(dir + "/out/results.csv", 1), j_before);
}

// A failed job is retried on a re-run: here its file was missing the first time.
TEST(Batch, AFailedJobIsRetriedOnAReRun) {
  const std::string dir = MakeTempDir();
  WriteFile(dir + "/jobs.txt", "p.yaml --command simulate --set control.intervals=4\n");
  const std::string batch = "batch '" + dir + "/jobs.txt' --jobs 1 --out '" + dir + "/out'";
  const RunResult first = RunDmoc(batch);
  EXPECT_EQ(first.exit_code, 1) << first.out << first.err;
  std::string header;
  EXPECT_EQ(ReadResults(dir + "/out/results.csv", &header).find(1)->second, "failed");

  WriteFile(dir + "/p.yaml", ReadFile(std::string(DMOC_SOURCE_DIR) + "/problems/pd-2a.yaml"));
  const RunResult again = RunDmoc(batch);
  EXPECT_EQ(again.exit_code, 0) << again.out << again.err;
  EXPECT_EQ(again.out.find("already finished"), std::string::npos) << again.out;
  const auto rows = ReadResults(dir + "/out/results.csv", &header);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows.find(1)->second, "ok");
}

// results.csv is rewritten after every finished job (it used to be at most once a second, and
// after a SIGKILL listed 2 of 4 finished jobs): killed at any moment, it lists every job that has
// its row, and at most one more per thread (finished, its row not yet written).
TEST(Batch, ResultsListEveryFinishedJobWhenKilled) {
  const std::string dir = KillGridBatchAfter(kGridJobs / 3);
  if (::testing::Test::HasFailure()) return;
  const std::string out = dir + "/out";
  std::string header;
  const std::multimap<int, std::string> listed = ReadResults(out + "/results.csv", &header);
  int with_row = 0;
  for (int id = 1; id <= kGridJobs; ++id) {
    char name[16];
    std::snprintf(name, sizeof name, "/%04d.json", id);
    if (ReadFile(out + "/jobs" + name).empty()) continue;
    ++with_row;
    EXPECT_EQ(listed.count(id), 1u) << "job " << id << " has its row but is not in results.csv";
  }
  EXPECT_GE(with_row, kGridJobs / 3);
  EXPECT_LE(static_cast<int>(listed.size()), with_row + 2);
}

// Design files run as batch jobs (dmoc design with the default minimiser): J is the design cost,
// equal to a direct dmoc design run's; a bad override fails its job naming the path; a re-run
// keeps the finished rows (the resolved design file is the key).
TEST(Batch, DesignFilesRunAsJobs) {
  const std::string dir = MakeTempDir();
  const std::string ds1 = std::string(DMOC_SOURCE_DIR) + "/problems/ds-1.yaml";
  WriteFile(dir + "/jobs.txt", ds1 + "\n" + ds1 + " --set design.parameters.base=bse\n" + ds1 +
                                   " --set design.variables.b7.upper=15\n");
  const std::string batch = "batch '" + dir + "/jobs.txt' --jobs 2 --out '" + dir + "/out'";
  const RunResult r = RunDmoc(batch);
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  std::string header;
  const std::string csv = ReadFile(dir + "/out/results.csv");
  const std::multimap<int, std::string> rows = ReadResults(dir + "/out/results.csv", &header);
  ASSERT_EQ(rows.size(), 3u) << csv;
  EXPECT_EQ(rows.find(1)->second, "ok") << csv;
  EXPECT_EQ(rows.find(2)->second, "failed") << csv;
  EXPECT_EQ(rows.find(3)->second, "ok") << csv;
  EXPECT_NE(csv.find("design.parameters.base: 'bse': unknown name"), std::string::npos) << csv;

  const RunResult direct = RunDmoc("design '" + ds1 + "' --quiet --out '" + dir + "/direct'");
  ASSERT_EQ(direct.exit_code, 0) << direct.err;
  const std::string summary = ReadFile(dir + "/direct/summary.json");
  const size_t at = summary.find("\"cost\": ");
  ASSERT_NE(at, std::string::npos);
  const double cost = std::stod(summary.substr(at + 8));
  EXPECT_NEAR(std::stod(ResultJ(dir + "/out/results.csv", 1)), cost, 1e-12 * cost);
  EXPECT_LT(cost, 0.0019);
  // A tighter bound on the coupler point's distance: a different, not smaller, deviation.
  EXPECT_GE(std::stod(ResultJ(dir + "/out/results.csv", 3)), cost * (1 - 1e-9));
  EXPECT_FALSE(ReadFile(dir + "/out/jobs/0001/analyses.csv").empty());

  const double finished = RowTime(dir + "/out/jobs/0001.json");
  const RunResult again = RunDmoc(batch);
  EXPECT_EQ(RowTime(dir + "/out/jobs/0001.json"), finished);
}

}  // namespace
}  // namespace apps_test
