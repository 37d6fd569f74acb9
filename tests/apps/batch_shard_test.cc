// dmoc batch --shard i/n and --merge through the binary: shards 0/3, 1/3, 2/3 (run by
// examples/slurm-array.sh as array tasks) merged give the unsharded batch's results.csv (but
// for host, rank and times); the partition is (k - 1) mod n; bad --shard text, inputs of
// different manifests and conflicting results are refused with exit 2, and a refused merge
// writes nothing.
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <set>

#include <gtest/gtest.h>

#include "tests/apps/batch_results.h"
#include "tests/apps/run_dmoc.h"

namespace apps_test {
namespace {

// A directory with the test manifest and the problems it names.
std::string ManifestDir() {
  const std::string dir = MakeTempDir();
  EXPECT_EQ(::symlink((std::string(DMOC_SOURCE_DIR) + "/problems").c_str(),
                      (dir + "/problems").c_str()), 0);
  WriteFile(dir + "/m.yaml", BatchTestManifest());
  return dir;
}

bool Exists(const std::string& path) {
  struct stat st;
  return ::stat(path.c_str(), &st) == 0;
}

RunResult Batch(const std::string& dir, const std::string& args) {
  return RunDmoc("batch '" + dir + "/m.yaml' " + args);
}

TEST(BatchShard, ShardsMergedEqualTheWholeBatch) {
  const std::string dir = ManifestDir();
  const RunResult whole = Batch(dir, "--jobs 2 --out '" + dir + "/whole'");
  ASSERT_EQ(whole.exit_code, 0) << whole.out << whole.err;
  // The shards as the example Slurm script runs them, array task i of 3.
  std::string merge = "batch --out '" + dir + "/merged' --merge";
  for (int i = 0; i < 3; ++i) {
    const std::string out = dir + "/study/shard-" + std::to_string(i);
    const int status = std::system(("SLURM_ARRAY_TASK_ID=" + std::to_string(i) +
                                    " SLURM_CPUS_PER_TASK=2 DMOC='" + DMOC_BINARY + "' bash '" +
                                    DMOC_SOURCE_DIR + "/examples/slurm-array.sh' '" + dir +
                                    "/m.yaml' '" + dir + "/study' 3 >/dev/null 2>&1").c_str());
    ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "task " << i;
    // Shard i holds the jobs k with (k - 1) mod 3 = i, and no other.
    const BatchResults shard = ReadBatchResults(out + "/results.csv");
    std::set<int> ids;
    for (const auto& row : shard.rows) ids.insert(row.first);
    std::set<int> expected;
    for (int k = 1; k <= kBatchTestJobs; ++k) {
      if ((k - 1) % 3 == i) expected.insert(k);
    }
    EXPECT_EQ(ids, expected) << "shard " << i;
    EXPECT_EQ(shard.rows.size(), expected.size());
    merge += " '" + out + "'";
  }
  const RunResult merged = RunDmoc(merge);
  ASSERT_EQ(merged.exit_code, 0) << merged.out << merged.err;
  const BatchResults a = ReadBatchResults(dir + "/whole/results.csv");
  const BatchResults b = ReadBatchResults(dir + "/merged/results.csv");
  EXPECT_EQ(a.header, b.header);
  ASSERT_EQ(static_cast<int>(a.rows.size()), kBatchTestJobs);
  for (const auto& row : a.rows) EXPECT_EQ(row.second[4], "ok") << "job " << row.first;
  EXPECT_EQ(a.Results(), b.Results());
  // The job directories come along, and the merged directory is a finished batch: a run of the
  // manifest into it skips every job.
  EXPECT_FALSE(ReadFile(dir + "/merged/jobs/0007/summary.json").empty());
  const RunResult again = Batch(dir, "--out '" + dir + "/merged'");
  EXPECT_EQ(again.exit_code, 0) << again.out << again.err;
  EXPECT_NE(again.out.find("20 already finished (skipped)"), std::string::npos) << again.out;
}

TEST(BatchShard, ResultsHaveHostAndRank) {
  const std::string dir = ManifestDir();
  const RunResult r = Batch(dir, "--shard 0/10 --out '" + dir + "/out'");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const BatchResults results = ReadBatchResults(dir + "/out/results.csv");
  ASSERT_EQ(results.header.size(), 11u);
  EXPECT_EQ(results.header[9], "host");
  EXPECT_EQ(results.header[10], "rank");
  ASSERT_EQ(results.rows.size(), 2u);  // jobs 1 and 11
  char host[256] = {0};
  ASSERT_EQ(::gethostname(host, sizeof host - 1), 0);
  EXPECT_EQ(results.Cell(11, "host"), host);
  EXPECT_EQ(results.Cell(11, "rank"), "0");
}

TEST(BatchShard, BadShardsAreRefused) {
  const std::string dir = ManifestDir();
  const std::pair<const char*, const char*> cases[] = {
      {"3/3", "--shard: i must be in 0..2, got '3/3'"},
      {"1/0", "--shard: n must be at least 1, got '1/0'"},
      {"a/3", "--shard: expected i/n with whole numbers 0 <= i < n, got 'a/3'"},
      {"-1/3", "--shard: expected i/n with whole numbers 0 <= i < n, got '-1/3'"},
      {"2", "--shard: expected i/n with whole numbers 0 <= i < n, got '2'"}};
  for (const auto& [shard, message] : cases) {
    const RunResult r = Batch(dir, std::string("--shard ") + shard + " --out '" + dir + "/out'");
    EXPECT_EQ(r.exit_code, 2) << shard << ": " << r.out << r.err;
    EXPECT_EQ(r.err, std::string("error: ") + message + "\n") << shard;
  }
  EXPECT_FALSE(Exists(dir + "/out"));
  // A shard's directory is its own: another shard would overwrite its results.csv.
  ASSERT_EQ(Batch(dir, "--shard 0/10 --out '" + dir + "/s'").exit_code, 0);
  const RunResult other = Batch(dir, "--shard 1/10 --out '" + dir + "/s'");
  EXPECT_EQ(other.exit_code, 2) << other.out << other.err;
  EXPECT_NE(other.err.find("holds shard 0/10 of a batch, this run is shard 1/10; each shard needs "
                           "its own --out directory"), std::string::npos) << other.err;
}

TEST(BatchShard, InconsistentMergesAreRefused) {
  const std::string dir = ManifestDir();
  ASSERT_EQ(Batch(dir, "--shard 0/10 --out '" + dir + "/a'").exit_code, 0);
  ASSERT_EQ(Batch(dir, "--shard 1/10 --out '" + dir + "/b'").exit_code, 0);
  // Another manifest: one target angle less.
  std::string fewer = BatchTestManifest();
  fewer.replace(fewer.find(", -1.9]"), 7, "]");
  WriteFile(dir + "/fewer.yaml", fewer);
  ASSERT_EQ(RunDmoc("batch '" + dir + "/fewer.yaml' --shard 1/10 --out '" + dir + "/c'").exit_code, 0);
  const RunResult different = RunDmoc("batch --merge '" + dir + "/a' '" + dir + "/c' --out '" +
                                      dir + "/m1'");
  EXPECT_EQ(different.exit_code, 2) << different.out << different.err;
  EXPECT_NE(different.err.find("error: " + dir + "/c: not the batch of " + dir + "/a's manifest"),
            std::string::npos) << different.err;
  EXPECT_FALSE(Exists(dir + "/m1"));

  // The same job with another result (its row edited) in two inputs.
  ASSERT_EQ(Batch(dir, "--shard 0/10 --out '" + dir + "/a2'").exit_code, 0);
  const std::string row_path = dir + "/a2/jobs/0001.json";
  std::string row = ReadFile(row_path);
  const size_t at = row.find("\"J\":");
  ASSERT_NE(at, std::string::npos) << row;
  row.insert(at + 4, "1");  // J = 1<digits>: another number
  WriteFile(row_path, row);
  const RunResult conflict = RunDmoc("batch --merge '" + dir + "/a' '" + dir + "/b' '" + dir +
                                     "/a2' --out '" + dir + "/m2'");
  EXPECT_EQ(conflict.exit_code, 2) << conflict.out << conflict.err;
  EXPECT_NE(conflict.err.find("error: " + dir + "/a2: job 1 has another result"),
            std::string::npos) << conflict.err;
  EXPECT_FALSE(Exists(dir + "/m2"));

  // Not a batch directory; the output among the inputs.
  const RunResult none = RunDmoc("batch --merge '" + dir + "' --out '" + dir + "/m3'");
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_EQ(none.err, "error: " + dir + ": no batch.json: not the output directory of dmoc batch\n");
  const RunResult self = RunDmoc("batch --merge '" + dir + "/a' '" + dir + "/b' --out '" + dir + "/b'");
  EXPECT_EQ(self.exit_code, 2);
  EXPECT_NE(self.err.find("is one of the merged directories"), std::string::npos) << self.err;

  // Two of ten shards merge, with the missing jobs named and exit 1.
  const RunResult partial = RunDmoc("batch --merge '" + dir + "/a' '" + dir + "/b' --out '" + dir + "/m4'");
  EXPECT_EQ(partial.exit_code, 1) << partial.out << partial.err;
  EXPECT_NE(partial.err.find("merge: 16 jobs have no row in any directory"), std::string::npos)
      << partial.err;
  EXPECT_EQ(ReadBatchResults(dir + "/m4/results.csv").rows.size(), 4u);
}

}  // namespace
}  // namespace apps_test
