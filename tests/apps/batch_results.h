// Reading a batch's results.csv in the batch tests: rows as cells (RFC 4180 quotes undone).
#pragma once

#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "tests/apps/run_dmoc.h"

namespace apps_test {

inline std::vector<std::string> CsvCells(const std::string& line) {
  std::vector<std::string> cells(1);
  bool quoted = false;
  for (size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        cells.back() += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        cells.back() += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      cells.emplace_back();
    } else {
      cells.back() += c;
    }
  }
  return cells;
}

// results.csv: the header's cells and job id -> the row's cells.
struct BatchResults {
  std::vector<std::string> header;
  std::multimap<int, std::vector<std::string>> rows;
  // The cell of `column` in job `id`'s row ("" when either is missing).
  std::string Cell(int id, const std::string& column) const {
    const auto it = rows.find(id);
    for (size_t c = 0; c < header.size() && it != rows.end(); ++c) {
      if (header[c] == column && c < it->second.size()) return it->second[c];
    }
    return "";
  }
  // Every row without the columns that say where and how fast it ran: equal for two batches
  // that computed the same results.
  std::multimap<int, std::vector<std::string>> Results() const {
    std::multimap<int, std::vector<std::string>> out;
    for (const auto& [id, cells] : rows) {
      std::vector<std::string> kept;
      for (size_t c = 0; c < cells.size() && c < header.size(); ++c) {
        if (header[c] != "wall_seconds" && header[c] != "host" && header[c] != "rank") {
          kept.push_back(cells[c]);
        }
      }
      out.emplace(id, kept);
    }
    return out;
  }
};

inline BatchResults ReadBatchResults(const std::string& path) {
  BatchResults r;
  std::istringstream in(ReadFile(path));
  std::string line;
  if (!std::getline(in, line)) return r;
  r.header = CsvCells(line);
  while (std::getline(in, line)) {
    const std::vector<std::string> cells = CsvCells(line);
    if (!cells.empty() && !cells[0].empty()) r.rows.emplace(std::stoi(cells[0]), cells);
  }
  return r;
}

// 20 short solves: the pendulum of PD-2b on a coarse control grid, to five target angles, over
// two horizons, with two masses.
inline const char* BatchTestManifest() {
  return R"(defaults:
  set: {control.intervals: 10}
jobs:
  - file: problems/pd-2b.yaml
    grid:
      parameters.theta_d: [-1.2, -1.4, -1.57, -1.7, -1.9]
      horizon.tf: [0.8, 1.0]
      parameters.m: [5, 10]
)";
}
constexpr int kBatchTestJobs = 20;

}  // namespace apps_test
