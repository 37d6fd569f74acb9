// The control section of a problem file: horizon (t0, tf) and control (parameterisation,
// grid, bounds, initial guess sampled on the grid).
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "apps/memory_estimate.h"
#include "apps/section_readers.h"
#include "apps/suggest.h"
#include "common/input_error.h"
#include "ocp/problem/control_parameterization.h"

namespace apps {
namespace {

// horizon: {t0, tf} or, with a free final time, {t0, tf: free, start, lower, upper}
// (docs/free-time-and-codesign.md §3): tf is then optimised in [lower, upper] from start.
void ReadFreeFinalTime(const SpecNode& node, ProblemSpec* spec) {
  node.ExpectMap({"t0", "tf", "start", "lower", "upper"});
  spec->free_final_time = true;
  const SpecNode start = node.Get("start"), lower = node.Get("lower"), upper = node.Get("upper");
  spec->tf = start.Number();
  spec->tf_lower = lower.Number();
  spec->tf_upper = upper.Number();
  if (!(spec->tf_lower > spec->t0))
    lower.Fail("must be greater than t0 = " + FormatNumber(spec->t0) + ", got " +
               FormatNumber(spec->tf_lower));
  if (!(spec->tf_upper >= spec->tf_lower))
    upper.Fail("must not be below lower = " + FormatNumber(spec->tf_lower) + ", got " +
               FormatNumber(spec->tf_upper));
  if (!(spec->tf >= spec->tf_lower && spec->tf <= spec->tf_upper))
    start.Fail("must lie in [lower, upper] = [" + FormatNumber(spec->tf_lower) + ", " +
               FormatNumber(spec->tf_upper) + "], got " + FormatNumber(spec->tf));
}

void ReadHorizon(const SpecNode& node, ProblemSpec* spec) {
  spec->t0 = node.Number("t0", 0.0);
  const SpecNode tf = node.Get("tf");
  if (tf.IsScalar() && tf.yaml().Scalar() == "free") return ReadFreeFinalTime(node, spec);
  node.ExpectMap({"t0", "tf"});
  spec->tf = tf.Number();
  if (!(spec->tf > spec->t0)) {
    tf.Fail("must be greater than t0 = " + FormatNumber(spec->t0) + ", got " +
            FormatNumber(spec->tf));
  }
}

// The index of input `name` (checked, with a "did you mean") among the problem's inputs.
int InputIndex(const SpecNode& where, const std::string& name,
               const std::vector<std::string>& inputs) {
  CheckKnown(where, name, inputs, "input");
  for (size_t j = 0; j < inputs.size(); ++j) {
    if (inputs[j] == name) return static_cast<int>(j);
  }
  return -1;
}

// control.bounds: per input (a map), or [lower, upper] for every input; -inf/+inf elsewhere.
void ReadBounds(const SpecNode& node, const std::vector<std::string>& inputs, ControlSpec* c) {
  const int nu = static_cast<int>(inputs.size());
  c->lower = Eigen::VectorXd::Constant(nu, -std::numeric_limits<double>::infinity());
  c->upper = Eigen::VectorXd::Constant(nu, std::numeric_limits<double>::infinity());
  auto read_bounds = [&](const SpecNode& b, int j) {
    if (!b.IsSequence() || b.yaml().size() != 2) {
      b.Fail("expected [lower, upper], got " + b.Describe());
    }
    const std::vector<SpecNode> lu = b.Items();
    c->lower[j] = lu[0].Number(true);
    c->upper[j] = lu[1].Number(true);
    if (c->lower[j] > c->upper[j]) {
      b.Fail("lower bound " + FormatNumber(c->lower[j]) + " is above upper bound " +
             FormatNumber(c->upper[j]));
    }
  };
  if (!node.Has("bounds")) return;
  const SpecNode bounds = node.Get("bounds");
  if (bounds.IsSequence()) {
    for (int j = 0; j < nu; ++j) read_bounds(bounds, j);
  } else {
    for (const auto& [name, b] : bounds.Entries()) read_bounds(b, InputIndex(b, name, inputs));
  }
}

// control.initial_guess: per input (a map), or one value or expression for every input, in t
// and the parameters; zero where the file gives none. Sampled where the parameterisation's
// coefficients live (Interpolate: node values (linear), interval midpoints (constant), the
// spline through the nodes and two points near the ends (cubic spline)); needs the bounds.
void ReadInitialGuess(const SpecNode& node, const std::vector<std::string>& inputs,
                      const ExpressionScope* parameters, const ProblemSpec& spec,
                      ControlSpec* c) {
  const int nu = static_cast<int>(inputs.size());
  const ocp::ControlParameterization param = [&] {
    try {
      return ocp::ControlParameterization(c->kind, nu, spec.t0, spec.tf, c->intervals);
    } catch (const common::InputError& e) {
      node.Fail(e.problem());
    }
  }();
  c->initial_coefficients = Eigen::VectorXd::Zero(param.num_parameters());
  if (!node.Has("initial_guess")) return;
  const SpecNode guess = node.Get("initial_guess");
  std::vector<std::pair<int, SpecNode>> guesses;
  if (guess.IsScalar()) {
    for (int j = 0; j < nu; ++j) guesses.emplace_back(j, guess);
  } else {
    for (const auto& [name, g] : guess.Entries()) guesses.emplace_back(InputIndex(g, name, inputs), g);
  }
  auto guess_at = [&](double t) {
    ExpressionScope scope;
    scope.resolve = [&](const std::string& s, double* value) {
      if (s == "t") {
        *value = t;
        return true;
      }
      return parameters->resolve(s, value);
    };
    scope.names = [&]() {
      std::vector<std::string> names = parameters->names();
      names.push_back("t");
      return names;
    };
    Eigen::VectorXd u = Eigen::VectorXd::Zero(nu);
    for (const auto& [j, g] : guesses) {
      const double value = g.NumberIn(scope);
      if (!std::isfinite(value)) {
        g.Fail("must be finite, got " + FormatNumber(value) + " at t = " + FormatNumber(t));
      }
      if (value < c->lower[j] || value > c->upper[j]) {
        g.Fail(FormatNumber(value) + " at t = " + FormatNumber(t) + " is outside the bounds [" +
               FormatNumber(c->lower[j]) + ", " + FormatNumber(c->upper[j]) + "]");
      }
      u[j] = value;
    }
    return u;
  };
  c->initial_coefficients = param.Interpolate(guess_at);
  // A spline through values inside the bounds can overshoot them between the nodes; its
  // coefficients held inside the bounds keep u inside (convex hull), so clamp them.
  for (int k = 0; k < param.num_basis(); ++k) {
    for (int j = 0; j < nu; ++j) {
      double& value = c->initial_coefficients[param.index(k, j)];
      value = std::min(std::max(value, c->lower[j]), c->upper[j]);
    }
  }
}

// The model's size from the bodies, joints and inputs, the grid and the solver options.
SolveSize SolveSizeOf(const ProblemSpec& spec) {
  SolveSize size;
  size.nq = 3 * static_cast<int>(spec.bodies.size());
  for (const JointSpec& j : spec.joints) size.nlambda += j.type == JointType::kLinear ? 1 : 2;
  size.nu = static_cast<int>(spec.inputs.size());
  size.kind = spec.control.kind;
  size.intervals = spec.control.intervals;
  size.options = spec.solver.options;
  return size;
}

void ReadControl(const SpecNode& node, const ExpressionScope* parameters, ProblemSpec* spec) {
  node.ExpectMap({"parameterization", "intervals", "initial_guess", "bounds"});
  ControlSpec& c = spec->control;
  if (node.Has("parameterization")) {
    const SpecNode p = node.Get("parameterization");
    if (!ocp::ParseControlKind(p.String(), &c.kind)) {
      p.Fail("unknown parameterization '" + p.String() + "'" +
             DidYouMean(p.String(), {"piecewise_constant", "piecewise_linear", "cubic_spline"}) +
             "; known: 'piecewise_constant', 'piecewise_linear', 'cubic_spline'");
    }
  }
  if (node.Has("intervals")) c.intervals = node.Get("intervals").Integer(1);
  // Before anything is allocated per interval.
  const std::string refusal = MemoryRefusal(SolveSizeOf(*spec));
  if (!refusal.empty()) (node.Has("intervals") ? node.Get("intervals") : node).Fail(refusal);
  const std::vector<std::string> inputs = spec->InputNames();
  ReadBounds(node, inputs, &c);
  ReadInitialGuess(node, inputs, parameters, *spec, &c);
}

}  // namespace

void ReadControlSection(const ProblemFileTop& top, ProblemSpec* spec) {
  ReadHorizon(top.At("horizon"), spec);
  ReadControl(top.AtOrEmpty("control"), top.scope(), spec);
}

}  // namespace apps
