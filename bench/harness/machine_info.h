// What a results file records about where and from what it was measured: machine (CPU model,
// cores, memory), compiler, build type, git revision and dirty flag, date, load average.
// Timings from different machines or loads are not comparable; ratios within one run are.
#pragma once

#include <array>
#include <string>

#include <nlohmann/json.hpp>

namespace bench {

// The 1, 5 and 15 minute load averages of /proc/loadavg (NaN when unreadable).
std::array<double, 3> LoadAverage();

// {cpu_model, cores, memory_gb, compiler, build_type, git_revision, git_dirty,
//  git_dirty_files, date_utc, hostname}. git_* from `git -C source_dir`; null when not a
// repository. The compiler and build type are those this executable was built with.
nlohmann::json MachineInfo(const std::string& source_dir);

// Current UTC time as ISO 8601 ("2024-05-01T12:34:56Z").
std::string UtcNow();

}  // namespace bench
