// The cost section of a problem file: running and terminal terms (weighted squares).
#include <string>
#include <vector>

#include "apps/section_readers.h"
#include "apps/suggest.h"

namespace apps {
namespace {

// One value per name, written as a single number (for all), a list (in the order of the
// names) or a map name -> value (which must cover every name).
// *paths: the path each value was read from.
std::vector<double> PerName(const SpecNode& node, const std::vector<std::string>& names,
                            bool non_negative, std::vector<std::string>* paths) {
  std::vector<double> out;
  auto read = [&](const SpecNode& n) {
    paths->push_back(n.path());
    return non_negative ? n.NonNegative() : n.Number();
  };
  if (node.IsScalar()) {
    out.assign(names.size(), read(node));
    paths->assign(names.size(), node.path());
  } else if (node.IsSequence()) {
    const std::vector<SpecNode> items = node.Items();
    if (items.size() != names.size()) {
      node.Fail("expected " + std::to_string(names.size()) + " values (one for each of " +
                QuotedList(names) + "), got " + std::to_string(items.size()));
    }
    for (const SpecNode& item : items) out.push_back(read(item));
  } else if (node.IsMap()) {
    const auto entries = node.Entries();
    for (const auto& [key, value] : entries) CheckKnown(value, key, names, "name in this term");
    for (const std::string& name : names) {
      bool found = false;
      for (const auto& [key, value] : entries) {
        if (key == name) {
          out.push_back(read(value));
          found = true;
        }
      }
      if (!found) node.Fail("no value for '" + name + "'");
    }
  } else {
    node.Fail("expected a number, a list or a map of values, got " + node.Describe());
  }
  return out;
}

void ReadCostTerm(const SpecNode& node, bool terminal, ProblemSpec* spec_out,
                  std::vector<CostTermSpec>* out) {
  const ProblemSpec& spec = *spec_out;
  ProblemSpec* spec_mut = spec_out;
  CostTermSpec term;
  term.path = node.path();
  const SpecNode type = node.Get("type");
  const std::string t = type.String();
  const std::vector<std::string> running_types = {"control", "reaction", "position", "velocity"};
  const std::vector<std::string> terminal_types = {"position", "velocity", "final_time"};
  const std::vector<std::string>& types = terminal ? terminal_types : running_types;
  bool known = false;
  for (const std::string& k : types) known = known || k == t;
  if (!known) {
    type.Fail("unknown " + std::string(terminal ? "terminal" : "running") + " cost type '" + t +
              "'" + DidYouMean(t, types) + "; known: " + QuotedList(types));
  }
  if (t == "final_time") {
    // h += weight * (tf - t0): not a square, kept apart (ProblemSpec::final_time_weight).
    node.ExpectMap({"type", "weight"});
    spec_mut->final_time_weight += node.Has("weight") ? node.Get("weight").NonNegative() : 1.0;
    return;
  }
  // The key that names what the term squares, and the names it may list.
  std::string key;
  std::vector<std::string> all;
  if (t == "control") {
    term.kind = CostKind::kControl;
    key = "inputs";
    all = spec.InputNames();
    node.ExpectMap({"type", "inputs", "weight"});
  } else if (t == "reaction") {
    term.kind = CostKind::kReaction;
    key = "joints";
    all = spec.JointNames();
    node.ExpectMap({"type", "joints", "components", "weight"});
  } else {
    term.kind = t == "position" ? CostKind::kPosition : CostKind::kVelocity;
    key = t == "position" ? "coordinates" : "velocities";
    all = t == "position" ? spec.CoordinateNames() : spec.VelocityNames();
    node.ExpectMap({"type", key, "target", "weight"});
  }
  if (all.empty()) {
    node.Fail("the problem has no " + std::string(t == "control" ? "inputs" : "joints") +
              " for a '" + t + "' term");
  }
  if (node.Has(key)) {
    const SpecNode names = node.Get(key);
    term.names = names.Names(&all);
    const std::vector<SpecNode> items =
        names.IsSequence() ? names.Items() : std::vector<SpecNode>{names};
    if (!(names.IsScalar() && names.String() == "all")) {
      for (size_t i = 0; i < items.size(); ++i) {
        CheckKnown(items[i], term.names[i], all, key == "inputs" ? "input" :
                   key == "joints" ? "joint" : key == "coordinates" ? "coordinate" : "velocity");
      }
    }
  } else if (node.Has("target") && node.Get("target").IsMap()) {
    for (const auto& [name, value] : node.Get("target").Entries()) {
      CheckKnown(value, name, all, key == "coordinates" ? "coordinate" : "velocity");
      term.names.push_back(name);
    }
  } else {
    term.names = all;
  }
  if (node.Has("components")) term.components = node.Get("components").Names();
  term.weights = node.Has("weight")
                     ? PerName(node.Get("weight"), term.names, true, &term.weight_paths)
                     : std::vector<double>(term.names.size(), 1.0);
  term.targets = node.Has("target")
                     ? PerName(node.Get("target"), term.names, false, &term.target_paths)
                     : std::vector<double>(term.names.size(), 0.0);
  term.weight_paths.resize(term.names.size());
  term.target_paths.resize(term.names.size());
  out->push_back(term);
}

void ReadCost(const SpecNode& node, ProblemSpec* spec) {
  node.ExpectMap({"running", "terminal"});
  if (node.Has("running")) {
    for (const SpecNode& item : node.Get("running").Items()) {
      ReadCostTerm(item, false, spec, &spec->running_cost);
    }
  }
  if (node.Has("terminal")) {
    for (const SpecNode& item : node.Get("terminal").Items()) {
      ReadCostTerm(item, true, spec, &spec->terminal_cost);
    }
  }
}

}  // namespace

void ReadCostSection(const ProblemFileTop& top, ProblemSpec* spec) {
  if (top.Has("cost")) ReadCost(top.At("cost"), spec);
}

}  // namespace apps
