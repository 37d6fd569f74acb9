// The files of a batch's output directory DIR (docs/batches.md):
//   DIR/batch.json       which batch wrote DIR: the manifest, a hash of every job's key, the
//                        shard (apps/batch_shard.h); what --merge checks its inputs against
//   DIR/jobs/<id>/       outputs of job <id> (summary.json, trajectory.csv)
//   DIR/jobs/<id>.json   the job's result row; written atomically as the job's last act, so it
//                        exists exactly when the job is finished (ok or failed)
//   DIR/results.csv      one row per finished job in manifest order, rewritten atomically
//                        (temporary + rename) at the start and after every finished job, before
//                        that job's row: at any moment, a kill included, it lists every job that
//                        has a row
#pragma once

#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "apps/batch_manifest.h"

namespace apps {

// results.csv: job,file,command,overrides,status,J,iterations,wall_seconds,error,host,rank.
std::string ResultsCsv(const std::map<int, nlohmann::json>& rows);

// The row at `path` if it parses (false when missing or unreadable).
bool ReadRow(const std::string& path, nlohmann::json* row);

// The row of a finished job that a re-run keeps: one for this very job (`key`) that did not fail.
bool ReadFinishedRow(const std::string& path, const nlohmann::json& key, nlohmann::json* row);

// A row without what says where and how fast it ran (host, rank, wall_seconds): two runs of a
// job gave the same result when these are equal.
nlohmann::json ResultPart(const nlohmann::json& row);

// Temporary files a killed run left behind (".<name>.tmp.XXXXXX", outputs.h) in `dir`.
void RemoveStaleTemporaries(const std::string& dir);

// DIR/batch.json.
struct BatchRecord {
  std::string manifest;                 // the path it was given
  std::string shard;                    // "i/n", empty for the whole manifest
  std::vector<std::string> job_hashes;  // Fnv1a64 of every job's key, in manifest order
  // One hash of job_hashes: equal for two runs of the same jobs on the same problem contents.
  std::string ManifestHash() const;
};
BatchRecord MakeBatchRecord(const std::string& manifest, const std::string& shard,
                            const std::map<int, nlohmann::json>& keys);
void WriteBatchRecord(const std::string& dir, const BatchRecord& record);
// False when DIR has no batch.json; throws common::InputError(DIR/batch.json, ...) when it does
// not parse.
bool ReadBatchRecord(const std::string& dir, BatchRecord* record);

}  // namespace apps
