// The files dmoc writes: DIR/trajectory.csv, DIR/summary.json (and the batch results). Every file
// is written to a temporary file in its target directory and renamed into place, so a reader
// (or a re-run after a crash or a kill) sees either the old file or the complete new one, never
// half. There is no fsync: that would guard against a power loss too, at several times the cost
// of a small batch job; after a power loss a re-run recomputes what was lost.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "dae/descriptor_model.h"
#include "dae/trajectory.h"

namespace apps {

// Creates the directory (and parents). Throws common::InputError(dir, ...) if that fails.
void MakeDirectories(const std::string& dir);

// MakeDirectories, then proves that a file can be created in `dir` (creates and removes an
// empty temporary). The commands call it before any solve, so that an unusable --out is an
// input error (exit 2) at once, not after minutes of work. Throws common::InputError(dir, ...).
void PrepareOutputDirectory(const std::string& dir);

// Writes `content` to `path` atomically (temporary file in the same directory, rename).
// Throws common::InputError(path, ...) on failure, leaving no temporary file behind.
void WriteFileAtomically(const std::string& path, const std::string& content);

// Reads a whole file; throws common::InputError(path, ...) when it cannot be read.
std::string ReadWholeFile(const std::string& path);

// Column names of trajectory.csv: t, inputs, coordinates, velocities, multipliers.
std::vector<std::string> TrajectoryColumns(const dae::DescriptorModel& model);

// trajectory.csv: header TrajectoryColumns, one row per output time, numbers in shortest
// round-trip form.
std::string TrajectoryCsv(const dae::DescriptorModel& model, const dae::Trajectory& trajectory);
// The same with extra columns after the model's (name, one value per output time).
using ExtraColumns = std::vector<std::pair<std::string, std::vector<double>>>;
std::string TrajectoryCsv(const dae::DescriptorModel& model, const dae::Trajectory& trajectory,
                          const ExtraColumns& extra);

// A numeric CSV table with a header (trajectory.csv, control files).
struct CsvTable {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
  int Column(const std::string& name) const;  // -1 if absent
};
// Throws common::InputError("<path>:<line>", ...) on a malformed file (a cell that is not a
// number, or not a finite one: nan, inf).
CsvTable ReadCsv(const std::string& path);

// The multiplier sign convention, stated in every summary.json.
extern const char* const kMultiplierConvention;

}  // namespace apps
