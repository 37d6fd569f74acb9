#include "apps/batch_manifest.h"

#include <sstream>

#include <yaml-cpp/yaml.h>

#include "apps/outputs.h"
#include "apps/problem_file.h"
#include "apps/spec_node.h"
#include "common/input_error.h"

namespace apps {
namespace {

const std::vector<std::string> kCommands = {"solve", "simulate"};
constexpr size_t kMaxJobs = 100000;

std::string Resolve(const std::string& manifest, const std::string& file) {
  if (file.empty() || file[0] == '/') return file;
  const size_t slash = manifest.find_last_of('/');
  return slash == std::string::npos ? file : manifest.substr(0, slash + 1) + file;
}

// A YAML value as override text: scalars as written, lists and maps in flow style.
std::string ValueText(const YAML::Node& node) {
  if (node.IsScalar()) return node.Scalar();
  YAML::Emitter e;
  e << YAML::Flow << node;
  return e.c_str();
}

void CheckCommand(const SpecNode& where, const std::string& command) {
  for (const std::string& c : kCommands) {
    if (c == command) return;
  }
  where.Fail("unknown command '" + command + "'; known: 'solve', 'simulate'");
}

std::vector<std::string> ReadSet(const SpecNode& node) {
  std::vector<std::string> out;
  if (node.IsMap()) {
    for (const auto& [path, value] : node.Entries()) out.push_back(path + "=" + ValueText(value.yaml()));
  } else {
    for (const SpecNode& item : node.Items()) {
      const std::string text = item.String();
      if (text.find('=') == std::string::npos) item.Fail("expected path=value, got '" + text + "'");
      out.push_back(text);
    }
  }
  return out;
}

struct Defaults {
  std::string command = "solve";
  std::vector<std::string> overrides;
};

void ExpandEntry(const SpecNode& entry, const Defaults& defaults, const std::string& manifest,
                 std::vector<BatchJob>* jobs) {
  BatchJob job;
  job.command = defaults.command;
  job.overrides = defaults.overrides;
  std::vector<std::pair<std::string, std::vector<std::string>>> grid;
  if (entry.IsScalar()) {
    job.file = entry.String();
  } else {
    entry.ExpectMap({"file", "command", "set", "grid"});
    job.file = entry.Get("file").String();
    if (entry.Has("command")) {
      job.command = entry.Get("command").String();
      CheckCommand(entry.Get("command"), job.command);
    }
    if (entry.Has("set")) {
      for (const std::string& o : ReadSet(entry.Get("set"))) job.overrides.push_back(o);
    }
    if (entry.Has("grid")) {
      for (const auto& [path, values] : entry.Get("grid").Entries()) {
        std::vector<std::string> texts;
        for (const SpecNode& v : values.Items()) texts.push_back(ValueText(v.yaml()));
        if (texts.empty()) values.Fail("the list of values is empty");
        grid.emplace_back(path, texts);
      }
    }
  }
  job.file = Resolve(manifest, job.file);
  // Cartesian product, first key slowest.
  std::vector<size_t> index(grid.size(), 0);
  for (;;) {
    BatchJob j = job;
    for (size_t g = 0; g < grid.size(); ++g) {
      j.overrides.push_back(grid[g].first + "=" + grid[g].second[index[g]]);
    }
    // A grid's jobs multiply: bound them before they exhaust the memory.
    if (jobs->size() >= kMaxJobs) {
      entry.Fail("the manifest expands to more than " + std::to_string(kMaxJobs) + " jobs");
    }
    j.id = static_cast<int>(jobs->size()) + 1;
    jobs->push_back(j);
    size_t g = grid.size();
    while (g > 0) {
      --g;
      if (++index[g] < grid[g].second.size()) break;
      index[g] = 0;
      if (g == 0) return;
    }
    if (grid.empty()) return;
  }
}

std::vector<std::string> Words(const std::string& line, const std::string& where) {
  std::vector<std::string> words;
  std::string word;
  bool in_word = false;
  char quote = 0;
  for (char c : line) {
    if (quote) {
      if (c == quote) {
        quote = 0;
      } else {
        word += c;
      }
    } else if (c == '\'' || c == '"') {
      quote = c;
      in_word = true;
    } else if (c == ' ' || c == '\t') {
      if (in_word) words.push_back(word);
      word.clear();
      in_word = false;
    } else {
      word += c;
      in_word = true;
    }
  }
  if (quote) throw common::InputError(where, "unterminated quote");
  if (in_word) words.push_back(word);
  return words;
}

std::vector<BatchJob> ReadLines(const std::string& text, const std::string& manifest) {
  std::vector<BatchJob> jobs;
  std::istringstream in(text);
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    const size_t hash = line.find('#');
    if (hash != std::string::npos) line = line.substr(0, hash);
    const std::string where = manifest + ": line " + std::to_string(number);
    const std::vector<std::string> words = Words(line, where);
    if (words.empty()) continue;
    BatchJob job;
    job.file = Resolve(manifest, words[0]);
    for (size_t i = 1; i < words.size(); ++i) {
      const std::string& w = words[i];
      if ((w == "--set" || w == "--command") && i + 1 < words.size()) {
        if (w == "--set") {
          job.overrides.push_back(words[++i]);
        } else {
          job.command = words[++i];
          bool known = false;
          for (const std::string& c : kCommands) known = known || c == job.command;
          if (!known) throw common::InputError(where, "unknown command '" + job.command + "'");
        }
      } else if (w.rfind("--set=", 0) == 0) {
        job.overrides.push_back(w.substr(6));
      } else {
        throw common::InputError(where, "unexpected '" + w +
                                         "' (expected FILE [--set PATH=VALUE]... [--command C])");
      }
    }
    job.id = static_cast<int>(jobs.size()) + 1;
    jobs.push_back(job);
  }
  return jobs;
}

}  // namespace

std::vector<BatchJob> ReadManifest(const std::string& manifest) {
  const std::string text = ReadWholeFile(manifest);
  YAML::Node root;
  bool yaml = false;
  try {
    root = YAML::Load(text);
    yaml = root.IsMap() || root.IsSequence();
  } catch (const YAML::Exception&) {
    yaml = false;  // not YAML: the plain one-job-per-line form
  }
  std::vector<BatchJob> jobs;
  if (!yaml) {
    jobs = ReadLines(text, manifest);
  } else {
    const SpecNode top(root, manifest, "", nullptr);
    Defaults defaults;
    SpecNode list = top;
    if (top.IsMap()) {
      top.ExpectMap({"defaults", "jobs"});
      if (top.Has("defaults")) {
        const SpecNode d = top.Get("defaults");
        d.ExpectMap({"command", "set"});
        if (d.Has("command")) {
          defaults.command = d.Get("command").String();
          CheckCommand(d.Get("command"), defaults.command);
        }
        if (d.Has("set")) defaults.overrides = ReadSet(d.Get("set"));
      }
      list = top.Get("jobs");
    }
    for (const SpecNode& entry : list.Items()) ExpandEntry(entry, defaults, manifest, &jobs);
  }
  if (jobs.empty()) throw common::InputError(manifest, "the manifest lists no jobs");
  return jobs;
}

}  // namespace apps
