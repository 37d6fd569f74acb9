// dmoc batch MANIFEST --jobs N --out DIR [--shard i/n]: many solves on N threads, resumable;
// under mpirun on every rank's N threads (apps/batch_mpi.h). Layout of DIR:
// apps/batch_directory.h; usage and guarantees: docs/batches.md.
//
// A re-run skips the jobs whose row exists, did not fail, and matches the manifest's job by
// content (JobKey: file, command, overrides, a hash of the problem as resolved after the
// overrides, the dmoc version and build identity): a batch killed half-way resumes where it
// stopped, a job whose problem file or dmoc's code changed runs again, and no job is listed
// twice. A failed job (status "failed": the file did not load, an integration or the optimiser
// failed, an output could not be written) is retried on every re-run; "not_converged" is a
// result and is kept.
// Jobs start largest first (EstimatedWork), so that the longest one does not start last and
// leave the other threads idle at the end (longest-processing-time scheduling); results.csv
// stays in manifest order. A job that finds a thread idle (the others have run out of jobs)
// borrows it for its Gauss-Newton model's backward solves (ocp/thread_budget.h).
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <map>
#include <memory>
#include <mutex>
#include <thread>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "apps/batch_directory.h"
#include "apps/batch_job.h"
#include "apps/batch_manifest.h"
#include "apps/batch_mpi.h"
#include "apps/batch_shard.h"
#include "apps/commands.h"
#include "apps/outputs.h"
#include "common/input_error.h"
#include "ocp/thread_budget.h"

namespace apps {
namespace {

std::string Duration(double seconds) {
  if (seconds < 60) return fmt::format("{:.1f} s", seconds);
  if (seconds < 3600) return fmt::format("{}m{:02d}s", int(seconds) / 60, int(seconds) % 60);
  return fmt::format("{}h{:02d}m", int(seconds) / 3600, (int(seconds) % 3600) / 60);
}

// The jobs of this run on rank 0: which are left (largest first) and the rows of the finished
// ones; the only writer of results.csv and DIR/jobs/<id>.json. Thread-safe.
class BatchLedger {
 public:
  BatchLedger(std::string out, std::map<int, nlohmann::json> rows,
              std::vector<const BatchJob*> todo, size_t total)
      : out_(std::move(out)), rows_(std::move(rows)), todo_(std::move(todo)), total_(total),
        skipped_(rows_.size()), tty_(::isatty(STDERR_FILENO)) {
    for (const auto& entry : rows_) failed_ += entry.second["status"] != "ok";
  }

  const BatchJob* Next() {
    const size_t k = next_++;
    return k < todo_.size() ? todo_[k] : nullptr;
  }

  // results.csv first: a kill between the two writes leaves a job listed whose row is
  // missing (it runs again next time), never a row that results.csv does not list.
  void Record(const nlohmann::json& row) {
    std::lock_guard<std::mutex> lock(mutex_);
    const int id = row["job"].get<int>();
    rows_[id] = row;
    try {
      WriteFileAtomically(out_ + "/results.csv", ResultsCsv(rows_));
      WriteFileAtomically(out_ + "/jobs/" + JobName(id) + ".json", row.dump() + "\n");
    } catch (const common::InputError& e) {
      fmt::print(stderr, "\nerror: {}\n", e.what());  // the job will run again next time
    }
    ++done_now_;
    if (row["status"] != "ok") {
      ++failed_;
      fmt::print(stderr, "{}job {} ({}) {}: {}\n", tty_ ? "\r\033[K" : "", id,
                 row["file"].get<std::string>(), row["status"].get<std::string>(),
                 row["error"].get<std::string>());
    }
    const double elapsed = Elapsed();
    const double left = elapsed / done_now_ * (todo_.size() - done_now_);
    fmt::print(stderr, "{}batch: {}/{} done, {} failed, elapsed {}, about {} left{}",
               tty_ ? "\r\033[K" : "", skipped_ + done_now_, total_, failed_, Duration(elapsed),
               Duration(left), tty_ ? "" : "\n");
    std::fflush(stderr);
  }

  void Finish() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (tty_ && !todo_.empty()) fmt::print(stderr, "\n");
    WriteFileAtomically(out_ + "/results.csv", ResultsCsv(rows_));
  }

  double Elapsed() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }
  size_t todo_size() const { return todo_.size(); }
  size_t skipped() const { return skipped_; }
  int failed() const { return failed_; }

 private:
  const std::string out_;
  std::mutex mutex_;
  std::map<int, nlohmann::json> rows_;
  const std::vector<const BatchJob*> todo_;
  const size_t total_, skipped_;
  const bool tty_;
  std::atomic<size_t> next_{0};
  size_t done_now_ = 0;
  int failed_ = 0;
  const std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

// Refuses to write a shard into a directory another shard (or the whole batch) writes: their
// results.csv would overwrite each other.
void CheckShardOfDirectory(const std::string& out, const BatchShard& shard) {
  BatchRecord before;
  if (!ReadBatchRecord(out, &before) || before.shard == shard.Text()) return;
  const auto name = [](const std::string& s) { return s.empty() ? "the whole manifest" : "shard " + s; };
  throw common::InputError(out, "holds " + name(before.shard) + " of a batch, this run is " +
                                    name(shard.Text()) +
                                    "; each shard needs its own --out directory");
}

// Rank 0's set-up: the jobs of this run (shard), their keys and finished rows, the directory
// prepared and results.csv reduced to the rows that still hold. Throws common::InputError.
std::unique_ptr<BatchLedger> PrepareBatch(const BatchOptions& options, const BatchShard& shard,
                                          const std::vector<BatchJob>& jobs,
                                          std::map<int, nlohmann::json>* keys) {
  const std::string jobs_dir = options.out + "/jobs";
  std::map<int, nlohmann::json> all_keys;
  for (const BatchJob& job : jobs) all_keys[job.id] = JobKey(job);
  CheckShardOfDirectory(options.out, shard);
  PrepareOutputDirectory(jobs_dir);
  WriteBatchRecord(options.out, MakeBatchRecord(options.manifest, shard.Text(), all_keys));

  std::map<int, nlohmann::json> rows;
  std::vector<const BatchJob*> todo;
  size_t total = 0;
  for (const BatchJob& job : jobs) {
    if (!shard.Contains(job)) continue;
    ++total;
    (*keys)[job.id] = all_keys[job.id];
    nlohmann::json row;
    if (ReadFinishedRow(jobs_dir + "/" + JobName(job.id) + ".json", all_keys[job.id], &row)) {
      rows[job.id] = row;
    } else {
      todo.push_back(&job);
      RemoveStaleTemporaries(jobs_dir + "/" + JobName(job.id));
    }
  }
  RemoveStaleTemporaries(jobs_dir);
  RemoveStaleTemporaries(options.out);
  // The rows of a previous run that no longer match (stale, failed) leave results.csv now.
  WriteFileAtomically(options.out + "/results.csv", ResultsCsv(rows));
  std::map<const BatchJob*, double> work;
  for (const BatchJob* job : todo) work[job] = EstimatedWork(*job);
  std::stable_sort(todo.begin(), todo.end(),
                   [&](const BatchJob* a, const BatchJob* b) { return work[a] > work[b]; });
  return std::make_unique<BatchLedger>(options.out, std::move(rows), std::move(todo), total);
}

std::string Header(const BatchOptions& options, const BatchShard& shard, size_t total,
                   size_t skipped) {
  std::string where = fmt::format("{} threads", options.jobs);
  if (MpiSize() > 1) where = fmt::format("{} ranks x {}", MpiSize(), where);
  return fmt::format("batch {}{}: {} jobs on {}{}\n", options.manifest,
                     shard.count > 1 ? " (shard " + shard.Text() + ")" : "", total, where,
                     skipped ? fmt::format(", {} already finished (skipped)", skipped) : "");
}

}  // namespace

int RunBatch(const BatchOptions& options) {
  if (options.jobs < 1) throw common::InputError("--jobs", "must be at least 1");
  if (options.out.empty()) throw common::InputError("--out", "an output directory is required");
  const BatchShard shard = ParseShard(options.shard);
  if (MpiRank() > 0) return RunRemoteRank(options.out + "/jobs", options.jobs);

  std::vector<BatchJob> jobs;
  std::map<int, nlohmann::json> keys;
  std::unique_ptr<BatchLedger> ledger;
  try {
    jobs = ReadManifest(options.manifest);
    ledger = PrepareBatch(options, shard, jobs, &keys);
  } catch (const common::InputError&) {
    StartRemoteRanks(kExitInputError);  // they return at once; this rank reports why
    throw;
  } catch (...) {
    StartRemoteRanks(kExitNumericalFailure);
    throw;
  }
  StartRemoteRanks(kExitOk);
  fmt::print("{}", Header(options, shard, ledger->skipped() + ledger->todo_size(),
                          ledger->skipped()));
  std::fflush(stdout);

  // Each worker holds a thread of the budget while it runs; one that has run out of jobs
  // returns it, and a job still running borrows it for its Gauss-Newton rows.
  ocp::ThreadBudget budget(options.jobs);
  const std::string host = HostName();
  auto worker = [&]() {
    const ocp::ThreadBudget::Lease own(&budget);
    while (const BatchJob* job = ledger->Next()) {
      nlohmann::json row = RunOneJob(*job, keys.at(job->id),
                                     options.out + "/jobs/" + JobName(job->id), &budget);
      row["host"] = host;
      row["rank"] = 0;
      ledger->Record(row);
    }
  };
  std::vector<std::thread> threads;
  const int n = static_cast<int>(std::min<size_t>(options.jobs, std::max<size_t>(1, ledger->todo_size())));
  for (int i = 0; i < n; ++i) threads.emplace_back(worker);
  ServeRemoteRanks(BatchQueue{[&] { return ledger->Next(); },
                              [&](const BatchJob& job) { return keys.at(job.id); },
                              [&](const nlohmann::json& row) { ledger->Record(row); }});
  for (std::thread& t : threads) t.join();
  ledger->Finish();

  const size_t total = ledger->skipped() + ledger->todo_size();
  const int failed = ledger->failed();
  fmt::print("batch: {} jobs, {} ok, {} failed ({} run now in {}); results in {}/results.csv\n",
             total, total - failed, failed, ledger->todo_size(), Duration(ledger->Elapsed()),
             options.out);
  return failed == 0 ? kExitOk : kExitNumericalFailure;
}

}  // namespace apps
