// dmoc batch --merge DIR... --out DIR: the output directories of shards (or of any runs of one
// manifest) combined into one, as the unsharded batch would have written it (docs/batches.md).
// Every input must hold a batch.json of the same manifest, job for job the same keys (file,
// command, overrides, resolved problem, dmoc version); a job whose row is in two inputs must
// have the same result there (all but host, rank and wall_seconds). Anything else is refused
// before a file is written.
#include <filesystem>
#include <map>
#include <set>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "apps/batch_directory.h"
#include "apps/batch_job.h"
#include "apps/commands.h"
#include "apps/outputs.h"
#include "common/input_error.h"

namespace apps {
namespace {

namespace fs = std::filesystem;

// The part of a row that JobKey made.
nlohmann::json KeyOfRow(const nlohmann::json& row) {
  nlohmann::json key;
  for (const char* k : {"file", "command", "overrides", "problem_hash", "dmoc_version"}) {
    if (row.contains(k)) key[k] = row[k];
  }
  return key;
}

std::string Summary(const nlohmann::json& row) {
  return fmt::format("status {}, J {}", row["status"].get<std::string>(), row["J"].dump());
}

bool SamePath(const std::string& a, const std::string& b) {
  std::error_code ea, eb;
  const fs::path pa = fs::weakly_canonical(a, ea), pb = fs::weakly_canonical(b, eb);
  return !ea && !eb && pa == pb;
}

struct MergedRow {
  nlohmann::json row;
  std::string dir;  // the input it was taken from
};

// The rows of `dir` that belong to the manifest (a row of an earlier manifest in the same
// directory does not), added to `rows`; throws on a job with another result than before.
void CollectRows(const std::string& dir, const BatchRecord& record,
                 std::map<int, MergedRow>* rows) {
  for (size_t k = 0; k < record.job_hashes.size(); ++k) {
    const int id = static_cast<int>(k) + 1;
    nlohmann::json row;
    if (!ReadRow(dir + "/jobs/" + JobName(id) + ".json", &row)) continue;
    if (row["job"] != id || Fnv1a64(KeyOfRow(row).dump()) != record.job_hashes[k]) continue;
    const auto it = rows->find(id);
    if (it == rows->end()) {
      (*rows)[id] = MergedRow{row, dir};
    } else if (ResultPart(it->second.row) != ResultPart(row)) {
      throw common::InputError(dir, fmt::format("job {} has another result ({}) than in {} ({}); "
                                                "refusing to merge",
                                                id, Summary(row), it->second.dir,
                                                Summary(it->second.row)));
    }
  }
}

// Same manifest, same problem contents: the records agree job for job.
void CheckSameManifest(const std::vector<std::string>& dirs,
                       const std::vector<BatchRecord>& records) {
  for (size_t i = 1; i < dirs.size(); ++i) {
    if (records[i].ManifestHash() == records[0].ManifestHash()) continue;
    std::string why = fmt::format("{} jobs against {}", records[i].job_hashes.size(),
                                  records[0].job_hashes.size());
    for (size_t k = 0; k < std::min(records[i].job_hashes.size(), records[0].job_hashes.size()); ++k) {
      if (records[i].job_hashes[k] != records[0].job_hashes[k]) {
        why = fmt::format("job {} differs: another file, command, override, problem content or "
                          "dmoc version", k + 1);
        break;
      }
    }
    throw common::InputError(dirs[i], fmt::format("not the batch of {}'s manifest ({}: {}, "
                                                  "here {}); refusing to merge",
                                                  dirs[0], why, records[0].manifest,
                                                  records[i].manifest));
  }
}

void WriteMerged(const std::string& out, const BatchRecord& record,
                 const std::map<int, MergedRow>& rows) {
  PrepareOutputDirectory(out + "/jobs");
  std::map<int, nlohmann::json> listed;
  for (const auto& [id, merged] : rows) {
    const std::string from = merged.dir + "/jobs/" + JobName(id);
    const std::string to = out + "/jobs/" + JobName(id);
    std::error_code error;
    if (fs::is_directory(from)) {
      fs::create_directories(to, error);
      if (!error) fs::copy(from, to, fs::copy_options::recursive | fs::copy_options::overwrite_existing, error);
    }
    if (error) throw common::InputError(to, "cannot copy the job's outputs: " + error.message());
    listed[id] = merged.row;
    WriteFileAtomically(to + ".json", merged.row.dump() + "\n");
  }
  BatchRecord whole = record;
  whole.shard.clear();
  WriteBatchRecord(out, whole);
  WriteFileAtomically(out + "/results.csv", ResultsCsv(listed));
}

}  // namespace

int RunBatchMerge(const std::vector<std::string>& dirs, const std::string& out) {
  if (dirs.empty()) throw common::InputError("--merge", "no directories to merge");
  if (out.empty()) throw common::InputError("--out", "an output directory is required");
  std::vector<BatchRecord> records(dirs.size());
  for (size_t i = 0; i < dirs.size(); ++i) {
    if (SamePath(dirs[i], out)) {
      throw common::InputError("--out", "'" + out + "' is one of the merged directories; merge "
                                        "into a new one");
    }
    if (!ReadBatchRecord(dirs[i], &records[i])) {
      throw common::InputError(dirs[i], "no batch.json: not the output directory of dmoc batch");
    }
  }
  CheckSameManifest(dirs, records);
  BatchRecord existing;
  if (ReadBatchRecord(out, &existing) && existing.ManifestHash() != records[0].ManifestHash()) {
    throw common::InputError(out, "holds the outputs of another batch; merge into a new directory");
  }
  std::map<int, MergedRow> rows;
  for (size_t i = 0; i < dirs.size(); ++i) CollectRows(dirs[i], records[i], &rows);
  WriteMerged(out, records[0], rows);

  const size_t total = records[0].job_hashes.size();
  std::vector<int> missing;
  int failed = 0;
  for (size_t k = 1; k <= total; ++k) {
    const auto it = rows.find(static_cast<int>(k));
    if (it == rows.end()) {
      missing.push_back(static_cast<int>(k));
    } else {
      failed += it->second.row["status"] != "ok";
    }
  }
  fmt::print("merge: {} directories, {} of {} jobs, {} not ok; results in {}/results.csv\n",
             dirs.size(), rows.size(), total, failed, out);
  if (!missing.empty()) {
    std::string list;
    for (size_t k = 0; k < missing.size() && k < 10; ++k) list += fmt::format(" {}", missing[k]);
    fmt::print(stderr, "merge: {} jobs have no row in any directory (a shard missing or "
                       "unfinished):{}{}\n",
               missing.size(), list, missing.size() > 10 ? " ..." : "");
  }
  return missing.empty() && failed == 0 ? kExitOk : kExitNumericalFailure;
}

}  // namespace apps
