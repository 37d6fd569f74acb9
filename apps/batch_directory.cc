#include "apps/batch_directory.h"

#include <dirent.h>
#include <unistd.h>

#include <fmt/format.h>

#include "apps/batch_job.h"
#include "apps/outputs.h"
#include "common/input_error.h"

namespace apps {
namespace {

// RFC 4180 quoting where needed.
std::string CsvCell(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string Number(const nlohmann::json& v) {
  return v.is_null() ? std::string() : fmt::format("{}", v.get<double>());
}

}  // namespace

std::string ResultsCsv(const std::map<int, nlohmann::json>& rows) {
  std::string out = "job,file,command,overrides,status,J,iterations,wall_seconds,error,host,rank\n";
  for (const auto& [id, r] : rows) {
    std::string overrides;
    for (const auto& o : r["overrides"]) overrides += (overrides.empty() ? "" : " ") + o.get<std::string>();
    // Rows of a dmoc before host and rank were recorded have neither: empty cells.
    const std::string host = r.contains("host") ? r["host"].get<std::string>() : "";
    const std::string rank = r.contains("rank") ? std::to_string(r["rank"].get<int>()) : "";
    out += fmt::format("{},{},{},{},{},{},{},{:.3f},{},{},{}\n", id,
                       CsvCell(r["file"].get<std::string>()),
                       CsvCell(r["command"].get<std::string>()), CsvCell(overrides),
                       r["status"].get<std::string>(), Number(r["J"]),
                       r["iterations"].is_null() ? "" : std::to_string(r["iterations"].get<int>()),
                       r["wall_seconds"].get<double>(), CsvCell(r["error"].get<std::string>()),
                       CsvCell(host), rank);
  }
  return out;
}

bool ReadRow(const std::string& path, nlohmann::json* row) {
  if (::access(path.c_str(), R_OK) != 0) return false;
  try {
    *row = nlohmann::json::parse(ReadWholeFile(path));
    return row->is_object() && row->contains("status") && row->contains("wall_seconds") &&
           row->contains("job");
  } catch (const std::exception&) {
    return false;  // unreadable: as if missing
  }
}

bool ReadFinishedRow(const std::string& path, const nlohmann::json& key, nlohmann::json* row) {
  if (!ReadRow(path, row)) return false;
  for (auto it = key.begin(); it != key.end(); ++it) {
    if (!row->contains(it.key()) || (*row)[it.key()] != it.value()) return false;
  }
  return (*row)["status"] != "failed";
}

nlohmann::json ResultPart(const nlohmann::json& row) {
  nlohmann::json r = row;
  for (const char* k : {"host", "rank", "wall_seconds"}) r.erase(k);
  return r;
}

void RemoveStaleTemporaries(const std::string& dir) {
  DIR* d = ::opendir(dir.c_str());
  if (!d) return;
  std::vector<std::string> stale;
  while (dirent* e = ::readdir(d)) {
    const std::string name = e->d_name;
    if (name.size() > 1 && name[0] == '.' && name.find(".tmp.") != std::string::npos) {
      stale.push_back(dir + "/" + name);
    }
  }
  ::closedir(d);
  for (const std::string& f : stale) ::unlink(f.c_str());
}

std::string BatchRecord::ManifestHash() const {
  std::string all;
  for (const std::string& h : job_hashes) all += h + "\n";
  return Fnv1a64(all);
}

BatchRecord MakeBatchRecord(const std::string& manifest, const std::string& shard,
                            const std::map<int, nlohmann::json>& keys) {
  BatchRecord r;
  r.manifest = manifest;
  r.shard = shard;
  for (const auto& entry : keys) r.job_hashes.push_back(Fnv1a64(entry.second.dump()));
  return r;
}

void WriteBatchRecord(const std::string& dir, const BatchRecord& record) {
  const nlohmann::json j = {{"manifest", record.manifest},
                            {"shard", record.shard},
                            {"manifest_hash", record.ManifestHash()},
                            {"job_hashes", record.job_hashes}};
  WriteFileAtomically(dir + "/batch.json", j.dump(1) + "\n");
}

bool ReadBatchRecord(const std::string& dir, BatchRecord* record) {
  const std::string path = dir + "/batch.json";
  if (::access(path.c_str(), F_OK) != 0) return false;
  try {
    const nlohmann::json j = nlohmann::json::parse(ReadWholeFile(path));
    record->manifest = j.at("manifest").get<std::string>();
    record->shard = j.at("shard").get<std::string>();
    record->job_hashes = j.at("job_hashes").get<std::vector<std::string>>();
  } catch (const nlohmann::json::exception& e) {
    throw common::InputError(path, std::string("not a batch record: ") + e.what());
  }
  return true;
}

}  // namespace apps
