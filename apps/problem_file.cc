// ParseProblem: the top level of a problem file (name, description, parameters, gravity,
// reference) and the section readers of section_readers.h in turn.
#include "apps/problem_file.h"

#include <cctype>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "apps/problem_parameters.h"
#include "apps/repeat_expansion.h"
#include "apps/section_readers.h"
#include "apps/spec_node.h"
#include "apps/suggest.h"
#include "common/input_error.h"

namespace apps {

const char* const kCoordinateSuffixes[3] = {"x", "y", "theta"};
const char* const kVelocitySuffixes[3] = {"vx", "vy", "omega"};

namespace {

std::vector<std::string> Suffixed(const std::vector<BodySpec>& bodies,
                                  const char* const suffixes[3]) {
  std::vector<std::string> out;
  for (const BodySpec& b : bodies) {
    for (int k = 0; k < 3; ++k) out.push_back(b.name + "." + suffixes[k]);
  }
  return out;
}

std::string Stem(const std::string& file) {
  size_t slash = file.find_last_of('/');
  std::string base = slash == std::string::npos ? file : file.substr(slash + 1);
  const size_t dot = base.find_last_of('.');
  return dot == std::string::npos || dot == 0 ? base : base.substr(0, dot);
}

// The problem's name names its output directory (out/<name>) and its rows in batch results, so
// it must be one path component: letters, digits, _ and -, starting with a letter, digit or _
// (no '/', no '.', so no "../" can lead outside out/).
std::string ProblemName(const SpecNode& node) {
  const std::string name = node.String();
  bool ok = std::isalnum(static_cast<unsigned char>(name[0])) || name[0] == '_';
  for (char c : name) {
    ok = ok && (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-');
  }
  if (!ok) {
    node.Fail("'" + name + "' is not a valid problem name (letters, digits, _ and -, starting "
              "with a letter, digit or _: it names the output directory)");
  }
  return name;
}

// Increasing scales in (0, 1], the last 1 (problems::ReferenceOptions::continuation).
void ReadContinuation(const SpecNode& node, std::vector<double>* out) {
  std::vector<double>& scales = *out;
  for (const SpecNode& item : node.Items()) {
    const double s = item.Positive();
    if (s > 1.0) item.Fail("a continuation scale must be in (0, 1], got " + FormatNumber(s));
    if (!scales.empty() && s <= scales.back()) {
      item.Fail("the scales must increase, got " + FormatNumber(s) + " after " +
                FormatNumber(scales.back()));
    }
    scales.push_back(s);
  }
  if (scales.empty() || scales.back() != 1.0)
    node.Fail("the last continuation scale must be 1 (the problem itself)");
}


void ReadReference(const SpecNode& r, ProblemSpec* spec) {
  r.ExpectMap({"model", "shooting_intervals", "continuation", "collocation_intervals"});
  spec->reference_model = r.Get("model").String();
  if (r.Has("shooting_intervals"))
    spec->reference_shooting_intervals = r.Get("shooting_intervals").Integer(2);
  if (r.Has("continuation")) ReadContinuation(r.Get("continuation"), &spec->reference_continuation);
  if (r.Has("collocation_intervals"))
    spec->reference_collocation_intervals = r.Get("collocation_intervals").Integer(2);
}

}  // namespace

SpecNode ProblemFileTop::At(const std::string& key) const {
  return SpecNode(root_.Get(key).yaml(), root_.file(), key, parameters_.scope());
}

SpecNode ProblemFileTop::AtOrEmpty(const std::string& key) const {
  if (Has(key)) return At(key);
  return SpecNode(YAML::Node(YAML::NodeType::Map), root_.file(), key, parameters_.scope());
}

void CheckName(const SpecNode& where, const std::string& name, const std::string& what) {
  bool ok = !name.empty() && (std::isalpha(static_cast<unsigned char>(name[0])) || name[0] == '_');
  for (char c : name) ok = ok && (std::isalnum(static_cast<unsigned char>(c)) || c == '_');
  if (!ok) {
    where.Fail("'" + name + "' is not a valid " + what +
               " name (letters, digits and _, starting with a letter)");
  }
}

void CheckKnown(const SpecNode& where, const std::string& name,
                const std::vector<std::string>& known, const std::string& what) {
  for (const std::string& k : known) {
    if (k == name) return;
  }
  where.Fail("unknown " + what + " '" + name + "'" + DidYouMean(name, known));
}

std::vector<std::string> ProblemSpec::CoordinateNames() const {
  return Suffixed(bodies, kCoordinateSuffixes);
}
std::vector<std::string> ProblemSpec::VelocityNames() const {
  return Suffixed(bodies, kVelocitySuffixes);
}
std::vector<std::string> ProblemSpec::InputNames() const {
  std::vector<std::string> out;
  for (const InputSpec& i : inputs) out.push_back(i.name);
  return out;
}
std::vector<std::string> ProblemSpec::JointNames() const {
  std::vector<std::string> out;
  for (const JointSpec& j : joints) out.push_back(j.name);
  return out;
}
std::vector<std::string> ProblemSpec::BodyNames() const {
  std::vector<std::string> out;
  for (const BodySpec& b : bodies) out.push_back(b.name);
  return out;
}

YAML::Node LoadYamlFile(const std::string& file) {
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec)) throw common::InputError(file, "is a directory, not a file");
  std::ifstream in(file);
  if (!in) throw common::InputError(file, "cannot open the file");
  try {
    return YAML::Load(in);
  } catch (const YAML::ParserException& e) {
    throw common::InputError(file + ": line " + std::to_string(e.mark.line + 1) + ", column " +
                              std::to_string(e.mark.column + 1),
                          "YAML syntax error: " + e.msg);
  } catch (const YAML::Exception& e) {
    throw common::InputError(file, "cannot read the file: " + e.msg);
  }
}

namespace {

// variables: name -> {start, lower, upper, scale} (the entry syntax of design files), read in
// the parameters' scope (before the variables join it).
void ReadVariables(const SpecNode& node, const ProblemParameters& parameters, ProblemSpec* spec) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const std::vector<std::string> parameter_names = parameters.scope()->names();
  for (const auto& [name, v] : node.Entries()) {
    if (!IsValidParameterName(name) || name == "t")
      v.Fail("'" + name + "' cannot be a variable name (letters, digits and _, not a function "
             "name, not t)");
    for (const std::string& p : parameter_names)
      if (p == name) v.Fail("'" + name + "' is already a parameter");
    v.ExpectMap({"start", "lower", "upper", "scale"});
    VariableSpec var;
    var.name = name;
    var.path = v.path();
    var.start = v.Get("start").Number();
    var.lower = v.Has("lower") ? v.Get("lower").Number(true) : -kInf;
    var.upper = v.Has("upper") ? v.Get("upper").Number(true) : kInf;
    var.scale = v.Has("scale") ? v.Get("scale").Positive() : 1.0;
    if (!(var.lower <= var.upper))
      v.Fail("lower bound " + FormatNumber(var.lower) + " is above upper bound " +
             FormatNumber(var.upper));
    if (!(var.start >= var.lower && var.start <= var.upper))
      v.Get("start").Fail("must lie in [lower, upper] = [" + FormatNumber(var.lower) + ", " +
                          FormatNumber(var.upper) + "], got " + FormatNumber(var.start));
    spec->variables.push_back(var);
  }
  if (spec->variables.empty()) node.Fail("declare at least one variable (or leave the key out)");
}

}  // namespace

ProblemSpec ParseProblem(const YAML::Node& yaml, const std::string& file) {
  return ParseProblemWith(yaml, file, ParseOptions());
}

ProblemSpec ParseProblemWith(const YAML::Node& yaml, const std::string& file,
                             const ParseOptions& options) {
  const SpecNode root(yaml, file, "", nullptr);
  if (!root.IsMap()) {
    root.Fail("expected a problem (a map with bodies, joints, ...), got " + root.Describe());
  }
  root.ExpectMap({"name", "description", "parameters", "variables", "gravity", "bodies",
                  "joints", "forces", "inputs", "initial_state", "horizon", "control", "cost",
                  "constraints", "solver", "reference"});
  ProblemParameters parameters;
  const ProblemFileTop top(root, parameters);
  ProblemSpec spec;
  spec.file = file;
  if (top.Has("parameters")) parameters.Read(top.At("parameters"));
  if (top.Has("variables")) {
    ReadVariables(top.At("variables"), parameters, &spec);
    std::vector<std::pair<std::string, double>> values;
    for (size_t k = 0; k < spec.variables.size(); ++k) {
      const bool given = options.variable_values && k < options.variable_values->size();
      values.emplace_back(spec.variables[k].name,
                          given ? (*options.variable_values)[k] : spec.variables[k].start);
    }
    parameters.SetVariables(values);
  }
  if (!options.tangent_of.empty()) parameters.SeedTangent(options.tangent_of);
  spec.parameters = parameters.EvaluateAll();
  spec.name = top.Has("name") ? ProblemName(top.At("name")) : Stem(file);
  if (top.Has("description")) spec.description = top.At("description").String();
  if (top.Has("gravity")) spec.gravity = top.At("gravity").Vector2();
  ReadModelSection(top, &spec);
  // The solver before the control: the control grid's memory check uses its options.
  ReadSolverSection(top, &spec);
  ReadControlSection(top, &spec);
  ReadCostSection(top, &spec);
  ReadConstraintSection(top, &spec);
  if (top.Has("reference")) ReadReference(top.At("reference"), &spec);
  spec.unused_parameters = parameters.Unused();
  if (options.tangents) *options.tangents = parameters.tangents();
  return spec;
}

ProblemSpec ReadProblemFile(const std::string& file, const std::vector<std::string>& overrides) {
  return ExpandAndParse(LoadYamlFile(file), file, overrides,
                        [](const YAML::Node& tree, const std::string& f) {
                          return ParseProblem(tree, f);
                        });
}

ProblemSpec ReadProblemFile(const std::string& file, const std::vector<std::string>& overrides,
                            YAML::Node* tree) {
  return ExpandAndParse(LoadYamlFile(file), file, overrides,
                        [tree](const YAML::Node& resolved, const std::string& f) {
                          *tree = YAML::Clone(resolved);
                          return ParseProblem(resolved, f);
                        });
}

}  // namespace apps
