// One field table per options struct (ocp::MinimizerOptions, ocp::ContinuationOptions,
// dae::IntegratorOptions): for every option a problem file may set, its key, how its value is
// read and checked, how it is echoed, and one line of documentation. The tables are the only
// place where a key meets its member, so the problem file's `solver:` section (ReadFields),
// summary.json's "solver" and "integrator" objects (EchoFields), the format reference
// (OptionsReference, printed by `dmoc options`, committed in apps/PROBLEM_FORMAT.md) and the
// bench's `--set` paths (SolverOverride) all use the same names.
//
// Keys are the member names except where the file's older spelling is kept: `time_limit`
// (member time_limit_seconds) and `integrator.restart_at_continuous_nodes` (member
// restart_at_continuous_breakpoints). Options that are not a setting of the problem
// (log_to_stdout, iteration_callback, thread_budget) and the integrator's error-weight
// internals (velocity_atol_factor, ..., whose defaults are measured, integrator_options.h) have
// no key.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "apps/spec_node.h"
#include "dae/integrator_options.h"
#include "ocp/minimizers/minimizer_options.h"
#include "ocp/solver_options.h"

namespace apps {

template <typename Options>
struct OptionField {
  std::string key;
  std::string value;  // the accepted values in words: "integer >= 1", "number > 0", "true, false"
  std::string doc;    // one line
  // Checks the node (failing with its path: "must be positive, got -1") and sets the member.
  std::function<void(const SpecNode&, Options*)> read;
  // The member as summary.json writes it (a name for an enum, null for an infinite number).
  std::function<nlohmann::json(const Options&)> echo;
};

template <typename Options>
using FieldTable = std::vector<OptionField<Options>>;

const FieldTable<ocp::MinimizerOptions>& MinimizerFields();
const FieldTable<ocp::ContinuationOptions>& ContinuationFields();
const FieldTable<dae::IntegratorOptions>& IntegratorFields();
const FieldTable<ocp::TranscriptionOptions>& TranscriptionFields();
const FieldTable<ocp::collocation::CollocationOptions>& CollocationFields();

template <typename Options>
std::vector<std::string> FieldKeys(const FieldTable<Options>& table) {
  std::vector<std::string> keys;
  for (const OptionField<Options>& f : table) keys.push_back(f.key);
  return keys;
}

// Reads every key of `node` that the table knows into *options (the caller has checked with
// SpecNode::ExpectMap that the map holds no other keys); keys the node lacks keep their value.
template <typename Options>
void ReadFields(const FieldTable<Options>& table, const SpecNode& node, Options* options) {
  for (const OptionField<Options>& f : table) {
    if (node.Has(f.key)) f.read(node.Get(f.key), options);
  }
}

// Every field of the table as a JSON object, in table order.
template <typename Options>
nlohmann::json EchoFields(const FieldTable<Options>& table, const Options& options) {
  nlohmann::json j = nlohmann::json::object();
  for (const OptionField<Options>& f : table) j[f.key] = f.echo(options);
  return j;
}

// The keys of the problem file's `solver:` map: the minimiser's, the continuation's, and
// "integrator" (a map with IntegratorFields' keys).
std::vector<std::string> SolverSectionKeys();

// The generated section of apps/PROBLEM_FORMAT.md: one markdown table per struct (key, value,
// default, meaning), defaults taken from default-constructed options.
std::string OptionsReference();

// "solver.<key>=<value>" (key "integrator.rtol" for the integrator's) for `--set`; throws
// std::invalid_argument for a key no table holds, so a renamed option cannot leave a stale
// override behind in the bench.
std::string SolverOverride(const std::string& key, const std::string& value);

}  // namespace apps
