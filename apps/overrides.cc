#include "apps/overrides.h"

#include <limits>
#include <vector>

#include "apps/suggest.h"
#include "common/input_error.h"

namespace apps {
namespace {

std::vector<std::string> Split(const std::string& path) {
  std::vector<std::string> parts;
  size_t start = 0;
  for (;;) {
    const size_t dot = path.find('.', start);
    parts.push_back(path.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
    if (dot == std::string::npos) return parts;
    start = dot + 1;
  }
}

// A list index below size, written in decimal digits (no sign, no overflow).
bool ParseIndex(const std::string& text, size_t size, size_t* index) {
  if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos) return false;
  if (text.size() > 18) return false;  // beyond any list, and beyond what stoull could hold
  *index = std::stoull(text);
  return *index < size;
}

std::string Join(const std::vector<std::string>& parts, size_t begin, size_t end) {
  std::string out;
  for (size_t i = begin; i < end; ++i) out += (i > begin ? "." : "") + parts[i];
  return out;
}

}  // namespace

void ApplyOverride(YAML::Node root, const std::string& assignment, const std::string& file) {
  const std::string where = file + ": --set " + assignment;
  const size_t eq = assignment.find('=');
  if (eq == std::string::npos) throw common::InputError(where, "expected PATH=VALUE");
  const std::string path = assignment.substr(0, eq);
  const std::string text = assignment.substr(eq + 1);
  if (path.empty()) throw common::InputError(where, "the path before '=' is empty");
  if (text.empty()) throw common::InputError(where, "the value after '=' is empty");
  YAML::Node value;
  try {
    value = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw common::InputError(where, "the value is not valid YAML: " + e.msg);
  }

  const std::vector<std::string> parts = Split(path);
  for (const std::string& p : parts) {
    if (p.empty()) throw common::InputError(where, "empty component in path '" + path + "'");
  }
  YAML::Node node = root;
  size_t i = 0;
  while (i < parts.size()) {
    const std::string here = i == 0 ? "the top level" : "'" + Join(parts, 0, i) + "'";
    if (node.IsSequence()) {
      const std::string& p = parts[i];
      size_t index = 0;
      if (!ParseIndex(p, node.size(), &index)) {
        if (node.size() == 0) {
          throw common::InputError(where, here + " is an empty list: it has no item '" + p + "'");
        }
        throw common::InputError(where, here + " is a list of " + std::to_string(node.size()) +
                                         " items: expected an index 0.." +
                                         std::to_string(node.size() - 1) + ", got '" + p + "'");
      }
      YAML::Node child = node[index];
      if (i + 1 == parts.size()) {
        child = value;
        return;
      }
      node.reset(child);  // rebinds the cursor (operator= would overwrite the tree)
      ++i;
      continue;
    }
    if (!node.IsMap()) {
      throw common::InputError(where, here + " is a single value, it has no '" + parts[i] + "'");
    }
    // Longest key made of parts[i..j) that the map holds.
    std::vector<std::string> keys;
    for (auto it = node.begin(); it != node.end(); ++it) keys.push_back(it->first.Scalar());
    size_t match = 0;
    for (size_t j = parts.size(); j > i && match == 0; --j) {
      const std::string candidate = Join(parts, i, j);
      for (const std::string& k : keys) {
        if (k == candidate) match = j;
      }
    }
    if (match == 0) {
      if (i + 1 < parts.size() || parts[i].empty()) {
        throw common::InputError(where, "no '" + parts[i] + "' in " + here +
                                         DidYouMean(parts[i], keys));
      }
      // A new key in `parameters` would be accepted as a parameter that nothing uses, so a
      // misspelt name would change nothing and say nothing.
      if (i == 1 && parts[0] == "parameters") {
        throw common::InputError(where, "no parameter '" + parts[i] + "' in the file" +
                                         DidYouMean(parts[i], keys) +
                                         " (--set changes a parameter, it cannot add one)");
      }
      node[parts[i]] = value;  // a new key; the parser judges it
      return;
    }
    const std::string key = Join(parts, i, match);
    if (match == parts.size()) {
      node[key] = value;
      return;
    }
    YAML::Node child = node[key];
    node.reset(child);
    i = match;
  }
}

}  // namespace apps
