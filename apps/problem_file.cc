#include "apps/problem_file.h"

#include "ocp/problem/control_parameterization.h"

#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <set>

#include "apps/overrides.h"
#include "apps/repeat_expansion.h"
#include "apps/spec_node.h"
#include "apps/suggest.h"
#include "common/input_error.h"
#include "ocp/problem/control_parameterization.h"

namespace apps {

const char* const kCoordinateSuffixes[3] = {"x", "y", "theta"};
const char* const kVelocitySuffixes[3] = {"vx", "vy", "omega"};

namespace {

constexpr const char* kGroundName = "ground";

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

// A name that can stand in dotted paths and column headers.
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

// Lazily evaluated `parameters:`, so that a parameter may use any other one, in any order.
class Parameters {
 public:
  Parameters() {
    scope_.resolve = [this](const std::string& name, double* value) { return Resolve(name, value); };
    scope_.names = [this]() {
      std::vector<std::string> names;
      for (const auto& entry : raw_) names.push_back(entry.first);
      return names;
    };
  }
  const ExpressionScope* scope() const { return &scope_; }

  void Read(const SpecNode& node) {
    for (const auto& [name, value] : node.Entries()) {
      if (!IsValidParameterName(name)) {
        value.Fail("'" + name + "' cannot be a parameter name (" +
                   (name == "pi" ? "pi is built in" : "use letters, digits and _, not a function name") +
                   ")");
      }
      if (name == "t") value.Fail("'t' is reserved for time (in control.initial_guess)");
      raw_.emplace_back(name, value);
    }
  }
  std::vector<std::pair<std::string, double>> EvaluateAll() {
    std::vector<std::pair<std::string, double>> out;
    for (const auto& entry : raw_) {
      double value = 0.0;
      Resolve(entry.first, &value);
      out.emplace_back(entry.first, value);
    }
    return out;
  }

 private:
  bool Resolve(const std::string& name, double* value) {
    const auto done = values_.find(name);
    if (done != values_.end()) {
      *value = done->second;
      return true;
    }
    for (const auto& [key, node] : raw_) {
      if (key != name) continue;
      for (const std::string& open : open_) {
        if (open == name) {
          std::string chain;
          for (const std::string& o : open_) chain += o + " -> ";
          node.Fail("circular definition (" + chain + name + ")");
        }
      }
      open_.push_back(name);
      *value = node.Number();
      open_.pop_back();
      values_[name] = *value;
      return true;
    }
    return false;
  }

  std::vector<std::pair<std::string, SpecNode>> raw_;
  std::map<std::string, double> values_;
  std::vector<std::string> open_;
  ExpressionScope scope_;
};

// One value per name, written as a single number (for all), a list (in the order of the
// names) or a map name -> value (which must cover every name).
std::vector<double> PerName(const SpecNode& node, const std::vector<std::string>& names,
                            bool non_negative) {
  std::vector<double> out;
  auto read = [&](const SpecNode& n) { return non_negative ? n.NonNegative() : n.Number(); };
  if (node.IsScalar()) {
    out.assign(names.size(), read(node));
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

class Reader {
 public:
  Reader(const YAML::Node& root, const std::string& file)
      : root_(root, file, "", nullptr), file_(file) {}

  ProblemSpec Read() {
    spec_.file = file_;
    if (!root_.IsMap()) root_.Fail("expected a problem (a map with bodies, joints, ...), got " +
                                   root_.Describe());
    root_.ExpectMap({"name", "description", "parameters", "gravity", "bodies", "joints",
                     "forces", "inputs", "initial_state", "horizon", "control", "cost",
                     "solver", "reference"});
    if (root_.Has("parameters")) parameters_.Read(At("parameters"));
    spec_.parameters = parameters_.EvaluateAll();
    spec_.name = root_.Has("name") ? At("name").String() : Stem(file_);
    if (root_.Has("description")) spec_.description = At("description").String();
    if (root_.Has("gravity")) spec_.gravity = At("gravity").Vector2();
    ReadBodies(At("bodies"));
    if (root_.Has("joints")) ReadJoints(At("joints"));
    if (root_.Has("forces")) ReadForces(At("forces"));
    ReadInputs(At("inputs"));
    if (root_.Has("initial_state")) ReadInitialState(At("initial_state"));
    ReadHorizon(At("horizon"));
    ReadControl(root_.Has("control") ? At("control") : SpecNode(YAML::Node(YAML::NodeType::Map), file_, "control", parameters_.scope()));
    if (root_.Has("cost")) ReadCost(At("cost"));
    if (root_.Has("solver")) ReadSolver(At("solver"));
    if (root_.Has("reference")) {
      const SpecNode r = At("reference");
      r.ExpectMap({"model", "shooting_intervals", "continuation"});
      spec_.reference_model = r.Get("model").String();
      if (r.Has("shooting_intervals"))
        spec_.reference_shooting_intervals = r.Get("shooting_intervals").Integer(2);
      if (r.Has("continuation")) ReadContinuation(r.Get("continuation"));
    }
    return spec_;
  }

 private:
  // Increasing scales in (0, 1], the last 1 (problems::ReferenceOptions::continuation).
  void ReadContinuation(const SpecNode& node) {
    std::vector<double>& scales = spec_.reference_continuation;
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

  // A top-level entry, with the parameters' scope for its expressions.
  SpecNode At(const std::string& key) const {
    const SpecNode n = root_.Get(key);
    return SpecNode(n.yaml(), file_, key, parameters_.scope());
  }

  std::string BodyName(const SpecNode& node, bool allow_ground) const {
    const std::string name = node.String();
    if (name == kGroundName) {
      if (allow_ground) return name;
      node.Fail("must be a body, not the ground");
    }
    std::vector<std::string> known = spec_.BodyNames();
    if (allow_ground) known.push_back(kGroundName);
    CheckKnown(node, name, known, "body");
    return name;
  }

  void ReadBodies(const SpecNode& node) {
    const auto entries = node.Entries();
    if (entries.empty()) node.Fail("a problem needs at least one body");
    for (const auto& [name, b] : entries) {
      CheckName(b, name, "body");
      if (name == kGroundName) b.Fail("'ground' is reserved for the fixed frame");
      b.ExpectMap({"mass", "inertia", "position", "angle", "velocity", "angular_velocity"});
      BodySpec body;
      body.name = name;
      body.path = b.path();
      body.mass = b.Get("mass").Positive();
      body.inertia = b.Get("inertia").Positive();
      if (b.Has("position")) body.position = b.Get("position").Vector2();
      body.angle = b.Number("angle", 0.0);
      if (b.Has("velocity")) body.velocity = b.Get("velocity").Vector2();
      body.angular_velocity = b.Number("angular_velocity", 0.0);
      spec_.bodies.push_back(body);
    }
  }

  void ReadJoints(const SpecNode& node) {
    for (const auto& [name, j] : node.Entries()) {
      CheckName(j, name, "joint");
      JointSpec joint;
      joint.name = name;
      joint.path = j.path();
      const SpecNode type = j.Get("type");
      const std::string t = type.String();
      if (t == "revolute" || t == "translational") {
        joint.type = t == "revolute" ? JointType::kRevolute : JointType::kTranslational;
        if (t == "revolute") {
          j.ExpectMap({"type", "body", "point", "other", "other_point"});
        } else {
          j.ExpectMap({"type", "body", "point", "axis", "other", "other_point"});
        }
        joint.body = BodyName(j.Get("body"), true);
        if (j.Has("other")) joint.other = BodyName(j.Get("other"), true);
        if (joint.other == joint.body) {
          (j.Has("other") ? j.Get("other") : j).Fail(
              joint.body == kGroundName ? "a joint needs at least one body besides the ground"
                                        : "a joint needs two different bodies");
        }
        if (j.Has("point")) joint.point = j.Get("point").Vector2();
        if (j.Has("other_point")) joint.other_point = j.Get("other_point").Vector2();
        if (j.Has("axis")) {
          joint.axis = j.Get("axis").Vector2();
          if (joint.axis.norm() == 0.0) j.Get("axis").Fail("the axis must not be zero");
        }
      } else if (t == "linear") {
        joint.type = JointType::kLinear;
        j.ExpectMap({"type", "terms", "constant"});
        const SpecNode terms = j.Get("terms");
        const std::vector<std::string> coordinates = spec_.CoordinateNames();
        bool any = false;
        for (const auto& [coordinate, coefficient] : terms.Entries()) {
          CheckKnown(coefficient, coordinate, coordinates, "coordinate");
          joint.terms.push_back({coordinate, coefficient.Number()});
          any = any || joint.terms.back().coefficient != 0.0;
        }
        if (!any) terms.Fail("needs at least one non-zero coefficient");
        joint.constant = j.Number("constant", 0.0);
      } else {
        type.Fail("unknown joint type '" + t + "'" +
                  DidYouMean(t, {"revolute", "translational", "linear"}) +
                  "; known: 'revolute', 'translational', 'linear'");
      }
      spec_.joints.push_back(joint);
    }
  }

  void ReadForces(const SpecNode& node) {
    for (const auto& [name, f] : node.Entries()) {
      CheckName(f, name, "force");
      ForceSpec force;
      force.name = name;
      force.path = f.path();
      const SpecNode type = f.Get("type");
      const std::string t = type.String();
      if (t == "spring") {
        force.type = ForceType::kSpring;
        f.ExpectMap({"type", "body", "point", "other", "other_point", "stiffness", "rest_length"});
        force.stiffness = f.Get("stiffness").NonNegative();
        if (f.Has("rest_length")) force.rest_length = f.Get("rest_length").NonNegative();
      } else if (t == "damper") {
        force.type = ForceType::kDamper;
        f.ExpectMap({"type", "body", "point", "other", "other_point", "damping"});
        force.damping = f.Get("damping").NonNegative();
      } else if (t == "torsional") {
        force.type = ForceType::kTorsional;
        f.ExpectMap({"type", "body", "other", "stiffness", "damping", "rest_angle"});
        if (!f.Has("stiffness") && !f.Has("damping")) {
          f.Fail("a torsional element needs 'stiffness', 'damping' or both");
        }
        if (f.Has("stiffness")) force.stiffness = f.Get("stiffness").NonNegative();
        if (f.Has("damping")) force.damping = f.Get("damping").NonNegative();
        force.rest_angle = f.Number("rest_angle", 0.0);
      } else {
        type.Fail("unknown force type '" + t + "'" +
                  DidYouMean(t, {"spring", "damper", "torsional"}) +
                  "; known: 'spring', 'damper', 'torsional'");
      }
      force.body = BodyName(f.Get("body"), true);
      if (f.Has("other")) force.other = BodyName(f.Get("other"), true);
      if (force.other == force.body) {
        (f.Has("other") ? f.Get("other") : f).Fail(
            force.body == kGroundName ? "a force element needs at least one body besides the ground"
                                      : "a force element needs two different bodies");
      }
      if (f.Has("point")) force.point = f.Get("point").Vector2();
      if (f.Has("other_point")) force.other_point = f.Get("other_point").Vector2();
      spec_.forces.push_back(force);
    }
  }

  void ReadInputs(const SpecNode& node) {
    const auto entries = node.Entries();
    if (entries.empty()) node.Fail("a problem needs at least one input");
    for (const auto& [name, in] : entries) {
      CheckName(in, name, "input");
      in.ExpectMap({"type", "body", "reaction_body"});
      InputSpec input;
      input.name = name;
      input.path = in.path();
      const SpecNode type = in.Get("type");
      const std::string t = type.String();
      if (t == "force_x") {
        input.kind = dae::InputKind::kForceX;
      } else if (t == "force_y") {
        input.kind = dae::InputKind::kForceY;
      } else if (t == "torque") {
        input.kind = dae::InputKind::kTorque;
      } else {
        type.Fail("unknown input type '" + t + "'" +
                  DidYouMean(t, {"force_x", "force_y", "torque"}) +
                  "; known: 'force_x', 'force_y', 'torque'");
      }
      input.body = BodyName(in.Get("body"), false);
      if (in.Has("reaction_body")) {
        input.reaction_body = BodyName(in.Get("reaction_body"), false);
        if (input.reaction_body == input.body) {
          in.Get("reaction_body").Fail("must differ from 'body'");
        }
      }
      spec_.inputs.push_back(input);
    }
  }

  void ReadInitialState(const SpecNode& node) {
    node.ExpectMap({"hold", "max_correction"});
    if (node.Has("hold")) {
      const SpecNode hold = node.Get("hold");
      std::vector<std::string> known = spec_.CoordinateNames();
      for (const std::string& v : spec_.VelocityNames()) known.push_back(v);
      spec_.initial_state.hold = hold.Names();
      const std::vector<SpecNode> items =
          hold.IsSequence() ? hold.Items() : std::vector<SpecNode>{hold};
      for (const SpecNode& item : items) CheckKnown(item, item.String(), known, "coordinate or velocity");
    }
    if (node.Has("max_correction")) {
      spec_.initial_state.max_correction = node.Get("max_correction").Positive();
    }
  }

  void ReadHorizon(const SpecNode& node) {
    node.ExpectMap({"t0", "tf"});
    spec_.t0 = node.Number("t0", 0.0);
    const SpecNode tf = node.Get("tf");
    spec_.tf = tf.Number();
    if (!(spec_.tf > spec_.t0)) {
      tf.Fail("must be greater than t0 = " + FormatNumber(spec_.t0) + ", got " +
              FormatNumber(spec_.tf));
    }
  }

  void ReadControl(const SpecNode& node) {
    node.ExpectMap({"parameterization", "intervals", "initial_guess", "bounds"});
    ControlSpec& c = spec_.control;
    if (node.Has("parameterization")) {
      const SpecNode p = node.Get("parameterization");
      if (!ocp::ParseControlKind(p.String(), &c.kind)) {
        p.Fail("unknown parameterization '" + p.String() + "'" +
               DidYouMean(p.String(), {"piecewise_constant", "piecewise_linear", "cubic_spline"}) +
               "; known: 'piecewise_constant', 'piecewise_linear', 'cubic_spline'");
      }
    }
    if (node.Has("intervals")) c.intervals = node.Get("intervals").Integer(1);
    const std::vector<std::string> inputs = spec_.InputNames();
    const int nu = static_cast<int>(inputs.size());
    auto input_index = [&](const SpecNode& where, const std::string& name) {
      CheckKnown(where, name, inputs, "input");
      for (int j = 0; j < nu; ++j) {
        if (inputs[j] == name) return j;
      }
      return -1;
    };

    c.lower = Eigen::VectorXd::Constant(nu, -std::numeric_limits<double>::infinity());
    c.upper = Eigen::VectorXd::Constant(nu, std::numeric_limits<double>::infinity());
    auto read_bounds = [&](const SpecNode& b, int j) {
      if (!b.IsSequence() || b.yaml().size() != 2) {
        b.Fail("expected [lower, upper], got " + b.Describe());
      }
      const std::vector<SpecNode> lu = b.Items();
      c.lower[j] = lu[0].Number(true);
      c.upper[j] = lu[1].Number(true);
      if (c.lower[j] > c.upper[j]) {
        b.Fail("lower bound " + FormatNumber(c.lower[j]) + " is above upper bound " +
               FormatNumber(c.upper[j]));
      }
    };
    // Per input (a map), or [lower, upper] for every input.
    if (node.Has("bounds")) {
      const SpecNode bounds = node.Get("bounds");
      if (bounds.IsSequence()) {
        for (int j = 0; j < nu; ++j) read_bounds(bounds, j);
      } else {
        for (const auto& [name, b] : bounds.Entries()) read_bounds(b, input_index(b, name));
      }
    }

    // The guess is sampled where the parameterisation's coefficients live (Interpolate: node
    // values (linear), interval midpoints (constant), the spline through the nodes and two
    // points near the ends (cubic spline)).
    const ocp::ControlParameterization param(c.kind, nu, spec_.t0, spec_.tf, c.intervals);
    c.initial_coefficients = Eigen::VectorXd::Zero(param.num_parameters());
    if (!node.Has("initial_guess")) return;
    // Per input (a map), or one value or expression for every input.
    const SpecNode guess = node.Get("initial_guess");
    std::vector<std::pair<int, SpecNode>> guesses;
    if (guess.IsScalar()) {
      for (int j = 0; j < nu; ++j) guesses.emplace_back(j, guess);
    } else {
      for (const auto& [name, g] : guess.Entries()) guesses.emplace_back(input_index(g, name), g);
    }
    auto guess_at = [&](double t) {
      Eigen::VectorXd u = Eigen::VectorXd::Zero(nu);
      for (const auto& [j, g] : guesses) {
        ExpressionScope scope;
        const ExpressionScope* outer = parameters_.scope();
        scope.resolve = [&](const std::string& s, double* value) {
          if (s == "t") {
            *value = t;
            return true;
          }
          return outer->resolve(s, value);
        };
        scope.names = [&]() {
          std::vector<std::string> names = outer->names();
          names.push_back("t");
          return names;
        };
        const double value = g.NumberIn(scope);
        if (!std::isfinite(value)) {
          g.Fail("must be finite, got " + FormatNumber(value) + " at t = " + FormatNumber(t));
        }
        if (value < c.lower[j] || value > c.upper[j]) {
          g.Fail(FormatNumber(value) + " at t = " + FormatNumber(t) + " is outside the bounds [" +
                 FormatNumber(c.lower[j]) + ", " + FormatNumber(c.upper[j]) + "]");
        }
        u[j] = value;
      }
      return u;
    };
    c.initial_coefficients = param.Interpolate(guess_at);
    // A spline through values inside the bounds can overshoot them between the nodes; its
    // coefficients held inside the bounds keep u inside (convex hull), so clamp them.
    for (int k = 0; k < param.num_basis(); ++k) {
      for (int j = 0; j < nu; ++j) {
        double& value = c.initial_coefficients[param.index(k, j)];
        value = std::min(std::max(value, c.lower[j]), c.upper[j]);
      }
    }
  }

  void ReadCostTerm(const SpecNode& node, bool terminal, std::vector<CostTermSpec>* out) {
    CostTermSpec term;
    term.path = node.path();
    const SpecNode type = node.Get("type");
    const std::string t = type.String();
    const std::vector<std::string> running_types = {"control", "reaction", "position", "velocity"};
    const std::vector<std::string> terminal_types = {"position", "velocity"};
    const std::vector<std::string>& types = terminal ? terminal_types : running_types;
    bool known = false;
    for (const std::string& k : types) known = known || k == t;
    if (!known) {
      type.Fail("unknown " + std::string(terminal ? "terminal" : "running") + " cost type '" + t +
                "'" + DidYouMean(t, types) + "; known: " + QuotedList(types));
    }
    // The key that names what the term squares, and the names it may list.
    std::string key;
    std::vector<std::string> all;
    if (t == "control") {
      term.kind = CostKind::kControl;
      key = "inputs";
      all = spec_.InputNames();
      node.ExpectMap({"type", "inputs", "weight"});
    } else if (t == "reaction") {
      term.kind = CostKind::kReaction;
      key = "joints";
      all = spec_.JointNames();
      node.ExpectMap({"type", "joints", "components", "weight"});
    } else {
      term.kind = t == "position" ? CostKind::kPosition : CostKind::kVelocity;
      key = t == "position" ? "coordinates" : "velocities";
      all = t == "position" ? spec_.CoordinateNames() : spec_.VelocityNames();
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
    term.weights = node.Has("weight") ? PerName(node.Get("weight"), term.names, true)
                                      : std::vector<double>(term.names.size(), 1.0);
    term.targets = node.Has("target") ? PerName(node.Get("target"), term.names, false)
                                      : std::vector<double>(term.names.size(), 0.0);
    out->push_back(term);
  }

  void ReadCost(const SpecNode& node) {
    node.ExpectMap({"running", "terminal"});
    if (node.Has("running")) {
      for (const SpecNode& item : node.Get("running").Items()) {
        ReadCostTerm(item, false, &spec_.running_cost);
      }
    }
    if (node.Has("terminal")) {
      for (const SpecNode& item : node.Get("terminal").Items()) {
        ReadCostTerm(item, true, &spec_.terminal_cost);
      }
    }
  }

  void ReadSolver(const SpecNode& node) {
    ocp::SolverOptions& o = spec_.solver.options;
    node.ExpectMap({"method", "max_iterations", "max_evaluations", "gradient_tolerance",
                    "cost_tolerance", "time_limit", "lbfgs_memory",
                    "gauss_newton_interval", "sweep_relaxation",
                    "sweep_anderson_memory", "sweep_adaptive_relaxation",
                    "mesh_continuation_intervals", "mesh_continuation_gradient_tolerance",
                    "accuracy_continuation", "continuation_rtol",
                    "continuation_gradient_tolerance", "integrator"});
    if (node.Has("method")) {
      const SpecNode m = node.Get("method");
      if (!ocp::ParseMethod(m.String(), &o.method)) {
        const std::vector<std::string> methods = {"lbfgs", "sweep", "newton-cg"};
        m.Fail("unknown method '" + m.String() + "'" + DidYouMean(m.String(), methods) +
               "; known: " + QuotedList(methods));
      }
    }
    if (node.Has("max_iterations")) o.max_iterations = node.Get("max_iterations").Integer(0);
    if (node.Has("max_evaluations")) o.max_evaluations = node.Get("max_evaluations").Integer(1);
    if (node.Has("gradient_tolerance")) {
      o.gradient_tolerance = node.Get("gradient_tolerance").NonNegative();
    }
    if (node.Has("cost_tolerance")) o.cost_tolerance = node.Get("cost_tolerance").NonNegative();
    if (node.Has("time_limit")) o.time_limit_seconds = node.Get("time_limit").Positive();
    if (node.Has("lbfgs_memory")) o.lbfgs_memory = node.Get("lbfgs_memory").Integer(1);
    if (node.Has("gauss_newton_interval")) {
      o.gauss_newton_interval = node.Get("gauss_newton_interval").Integer(0);
    }
    if (node.Has("sweep_relaxation")) o.sweep_relaxation = node.Get("sweep_relaxation").Positive();
    if (node.Has("sweep_anderson_memory")) {
      o.sweep_anderson_memory = node.Get("sweep_anderson_memory").Integer(0);
    }
    if (node.Has("sweep_adaptive_relaxation")) {
      o.sweep_adaptive_relaxation = node.Get("sweep_adaptive_relaxation").Bool();
    }
    // ocp::Solve's stages before the requested accuracy (solver_options.h).
    if (node.Has("mesh_continuation_intervals")) {
      o.mesh_continuation_intervals = node.Get("mesh_continuation_intervals").Integer(0);
    }
    if (node.Has("mesh_continuation_gradient_tolerance")) {
      o.mesh_continuation_gradient_tolerance =
          node.Get("mesh_continuation_gradient_tolerance").Positive();
    }
    if (node.Has("accuracy_continuation")) {
      o.accuracy_continuation = node.Get("accuracy_continuation").Bool();
    }
    if (node.Has("continuation_rtol")) o.continuation_rtol = node.Get("continuation_rtol").Positive();
    if (node.Has("continuation_gradient_tolerance")) {
      o.continuation_gradient_tolerance = node.Get("continuation_gradient_tolerance").Positive();
    }
    if (node.Has("integrator")) {
      const SpecNode in = node.Get("integrator");
      in.ExpectMap({"formulation", "rtol", "atol", "max_steps", "initial_step", "max_order",
                    "restart_at_continuous_nodes", "checkpoint_steps"});
      dae::IntegratorOptions& io = o.integrator;
      if (in.Has("formulation")) {
        const SpecNode f = in.Get("formulation");
        if (!dae::ParseFormulation(f.String(), &io.formulation)) {
          f.Fail("unknown formulation '" + f.String() + "'" +
                 DidYouMean(f.String(), {"ggl", "index3"}) + "; known: 'ggl', 'index3'");
        }
      }
      if (in.Has("rtol")) io.rtol = in.Get("rtol").Positive();
      if (in.Has("atol")) io.atol = in.Get("atol").Positive();
      if (in.Has("max_steps")) io.max_steps = in.Get("max_steps").Integer(1);
      if (in.Has("initial_step")) io.initial_step = in.Get("initial_step").NonNegative();
      if (in.Has("max_order")) {
        const SpecNode mo = in.Get("max_order");
        io.max_order = mo.Integer(1);
        if (io.max_order > 5) mo.Fail("must be at most 5 (BDF), got " + std::to_string(io.max_order));
      }
      // Integrate across the nodes where the control is continuous (cubic spline: all of them;
      // piecewise linear: where only the slope jumps) instead of restarting at each.
      if (in.Has("restart_at_continuous_nodes")) {
        io.restart_at_continuous_breakpoints = in.Get("restart_at_continuous_nodes").Bool();
      }
      if (in.Has("checkpoint_steps")) io.checkpoint_steps = in.Get("checkpoint_steps").Integer(1);
      std::string error;
      if (!io.IsValid(&error)) in.Fail(error);
    }
    std::string error;
    if (!o.IsValid(&error)) node.Fail(error);
  }

  SpecNode root_;
  std::string file_;
  Parameters parameters_;
  ProblemSpec spec_;
};

}  // namespace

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

ProblemSpec ParseProblem(const YAML::Node& root, const std::string& file) {
  return Reader(root, file).Read();
}

ProblemSpec ReadProblemFile(const std::string& file, const std::vector<std::string>& overrides) {
  return ExpandAndParse(LoadYamlFile(file), file, overrides, ParseProblem);
}

}  // namespace apps
