#include "apps/outputs.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <fmt/format.h>

#include "common/input_error.h"

namespace apps {

const char* const kMultiplierConvention =
    "M q'' - Phi_q^T lambda = f; a joint's multipliers are the force (and moment) its 'other' "
    "body exerts on its 'body' (revolute: fx, fy in world axes)";

void MakeDirectories(const std::string& dir) {
  if (dir.empty()) return;
  std::string partial;
  size_t start = 0;
  while (start <= dir.size()) {
    const size_t slash = dir.find('/', start);
    partial = dir.substr(0, slash == std::string::npos ? dir.size() : slash);
    if (!partial.empty() && ::mkdir(partial.c_str(), 0777) != 0 && errno != EEXIST) {
      throw common::InputError(dir, std::string("cannot create the directory: ") +
                                     std::strerror(errno));
    }
    if (slash == std::string::npos) break;
    start = slash + 1;
  }
  struct stat st;
  if (::stat(dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode)) {
    throw common::InputError(dir, "exists and is not a directory");
  }
}

void PrepareOutputDirectory(const std::string& dir) {
  MakeDirectories(dir);
  std::string probe = (dir.empty() ? std::string(".") : dir) + "/.dmoc-write-test.XXXXXX";
  std::vector<char> name(probe.begin(), probe.end());
  name.push_back('\0');
  const int fd = ::mkstemp(name.data());
  if (fd < 0) {
    throw common::InputError(dir, std::string("cannot write in the directory: ") +
                                   std::strerror(errno));
  }
  ::close(fd);
  ::unlink(name.data());
}

void WriteFileAtomically(const std::string& path, const std::string& content) {
  const size_t slash = path.find_last_of('/');
  const std::string dir = slash == std::string::npos ? "." : path.substr(0, slash);
  const std::string base = slash == std::string::npos ? path : path.substr(slash + 1);
  std::string tmp = dir + "/." + base + ".tmp.XXXXXX";
  std::vector<char> name(tmp.begin(), tmp.end());
  name.push_back('\0');
  const int fd = ::mkstemp(name.data());
  if (fd < 0) {
    throw common::InputError(path, std::string("cannot create a temporary file: ") +
                                    std::strerror(errno));
  }
  tmp = name.data();
  const char* p = content.data();
  size_t left = content.size();
  bool ok = true;
  while (left > 0 && ok) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0 && errno == EINTR) continue;
    ok = n > 0;
    if (ok) {
      p += n;
      left -= static_cast<size_t>(n);
    }
  }
  const int saved = errno;
  ok = ok && ::fchmod(fd, 0644) == 0;
  ok = (::close(fd) == 0) && ok;
  if (!ok || std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = ok ? errno : saved;
    ::unlink(tmp.c_str());
    throw common::InputError(path, std::string("cannot write the file: ") + std::strerror(err));
  }
}

std::string ReadWholeFile(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw common::InputError(path, "is a directory, not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw common::InputError(path, "cannot open the file");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::string> TrajectoryColumns(const dae::DescriptorModel& model) {
  std::vector<std::string> columns{"t"};
  for (const auto& group : {model.input_names(), model.coordinate_names(),
                            model.velocity_names(), model.multiplier_names()}) {
    columns.insert(columns.end(), group.begin(), group.end());
  }
  return columns;
}

std::string TrajectoryCsv(const dae::DescriptorModel& model, const dae::Trajectory& tr) {
  return TrajectoryCsv(model, tr, {});
}

std::string TrajectoryCsv(const dae::DescriptorModel& model, const dae::Trajectory& tr,
                          const ExtraColumns& extra) {
  fmt::memory_buffer out;
  std::vector<std::string> columns = TrajectoryColumns(model);
  for (const auto& [name, values] : extra) columns.push_back(name);
  for (size_t i = 0; i < columns.size(); ++i) {
    fmt::format_to(std::back_inserter(out), "{}{}", i ? "," : "", columns[i]);
  }
  out.push_back('\n');
  for (size_t k = 0; k < tr.t.size(); ++k) {
    fmt::format_to(std::back_inserter(out), "{}", tr.t[k]);
    for (const Eigen::MatrixXd* m : {&tr.u, &tr.q, &tr.v, &tr.lambda}) {
      for (Eigen::Index r = 0; r < m->rows(); ++r) {
        fmt::format_to(std::back_inserter(out), ",{}", (*m)(r, static_cast<Eigen::Index>(k)));
      }
    }
    for (const auto& column : extra) fmt::format_to(std::back_inserter(out), ",{}", column.second[k]);
    out.push_back('\n');
  }
  return fmt::to_string(out);
}

int CsvTable::Column(const std::string& name) const {
  for (size_t i = 0; i < columns.size(); ++i) {
    if (columns[i] == name) return static_cast<int>(i);
  }
  return -1;
}

namespace {
std::vector<std::string> SplitCsvLine(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::istringstream s(line);
  while (std::getline(s, cell, ',')) {
    const size_t a = cell.find_first_not_of(" \t\r");
    const size_t b = cell.find_last_not_of(" \t\r");
    cells.push_back(a == std::string::npos ? "" : cell.substr(a, b - a + 1));
  }
  if (!line.empty() && line.back() == ',') cells.push_back("");
  return cells;
}
}  // namespace

CsvTable ReadCsv(const std::string& path) {
  std::istringstream in(ReadWholeFile(path));
  CsvTable table;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    const std::vector<std::string> cells = SplitCsvLine(line);
    const std::string where = path + ":" + std::to_string(number);
    if (table.columns.empty()) {
      table.columns = cells;
      continue;
    }
    if (cells.size() != table.columns.size()) {
      throw common::InputError(where, "expected " + std::to_string(table.columns.size()) +
                                       " values, got " + std::to_string(cells.size()));
    }
    std::vector<double> row;
    for (size_t i = 0; i < cells.size(); ++i) {
      char* end = nullptr;
      const double value = std::strtod(cells[i].c_str(), &end);
      if (cells[i].empty() || *end != '\0') {
        throw common::InputError(where, "column '" + table.columns[i] + "': not a number: '" +
                                         cells[i] + "'");
      }
      if (!std::isfinite(value)) {
        throw common::InputError(where, "column '" + table.columns[i] + "': must be finite, got '" +
                                         cells[i] + "'");
      }
      row.push_back(value);
    }
    table.rows.push_back(std::move(row));
  }
  if (table.columns.empty()) throw common::InputError(path, "the file is empty");
  return table;
}

}  // namespace apps
