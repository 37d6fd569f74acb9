#include "apps/reference_collocation_builder.h"

#include <cmath>
#include <map>
#include <optional>

#include <fmt/format.h>

#include "apps/expression.h"
#include "apps/expression_probe.h"
#include "apps/problem_file.h"
#include "apps/reference_mapper.h"
#include "apps/spec_node.h"
#include "common/input_error.h"

namespace apps {
namespace {

class CollocationMapper {
 public:
  CollocationMapper(const LoadedProblem& p, const ProblemSpec& reduced)
      : s_(p.spec), base_(reduced), probe_(p.spec) {}

  [[noreturn]] void Fail(const std::string& path, const std::string& what) const {
    base_.Fail(path, what);
  }

  // g at every sample point; refused when the expression does not compile over the names.
  std::vector<double> Values(const ConstraintSpec& c) const {
    try {
      return probe_.Values(c.expression);
    } catch (const ExpressionError& e) {
      Fail(c.path, std::string("'") + c.expression + "': " + e.what());
    }
  }

  // The minimal state's names: link angles, then angular velocities.
  std::vector<std::string> MinimalState() const {
    std::vector<std::string> out;
    for (const BodySpec& b : s_.bodies) out.push_back(b.name + ".theta");
    for (const BodySpec& b : s_.bodies) out.push_back(b.name + ".omega");
    return out;
  }

  CollocationConstraintMap Terminal(const ConstraintSpec& c) const {
    const std::vector<double> g = Values(c);
    const std::vector<std::string> state = MinimalState();
    for (size_t i = 0; i < state.size(); ++i) {
      const std::optional<AffineFit> fit = ExpressionProbe::Fit(g, probe_.Column(state[i]));
      if (!fit) continue;
      if (c.lower != c.upper)
        Fail(c.path, "the reference imposes terminal equalities only; it cannot represent "
                     "bounds on '" + c.expression + "'");
      CollocationConstraintMap m{c.name, "terminal", static_cast<int>(i), fit->a, fit->b,
                                 c.lower, c.upper};
      return m;
    }
    Fail(c.path, "the reference imposes terminal equalities on one of " + QuotedList(state) +
                     " each (or an affine function of one); it cannot represent '" +
                     c.expression + "'");
  }

  CollocationConstraintMap Path(const ConstraintSpec& c) const {
    const JointSpec& first = s_.joints.at(0);
    const std::optional<AffineFit> fit =
        ExpressionProbe::Fit(Values(c), probe_.ForceNorm(first.name));
    const std::string norm = "sqrt(" + first.name + ".fx^2 + " + first.name + ".fy^2)";
    if (!fit)
      Fail(c.path, "the reference's one path constraint is an upper bound on " + norm +
                       "; it cannot represent '" + c.expression + "'");
    const bool upper = fit->a > 0.0 ? std::isfinite(c.upper) && !std::isfinite(c.lower)
                                    : std::isfinite(c.lower) && !std::isfinite(c.upper);
    if (!upper)
      Fail(c.path, "the reference bounds " + norm + " from above only");
    return CollocationConstraintMap{c.name, "path", -1, fit->a, fit->b, c.lower, c.upper};
  }

 private:
  const ProblemSpec& s_;
  ReferenceMapper base_;
  ExpressionProbe probe_;
};

// The torsional spring ground - first link, if the file has one: removed from *reduced (whose
// mapper then refuses every other force element by name).
std::optional<ForceSpec> TakeGroundSpring(const ProblemSpec& s, ProblemSpec* reduced) {
  for (size_t k = 0; k < s.forces.size(); ++k) {
    const ForceSpec& f = s.forces[k];
    if (f.type != ForceType::kTorsional || s.bodies.empty() || f.body != s.bodies[0].name ||
        f.other != "ground")
      continue;
    reduced->forces.erase(reduced->forces.begin() + static_cast<long>(k));
    return f;
  }
  return std::nullopt;
}

// The kind of a file constraint ("terminal", "path", "integral"), as the reader
// (constraint_section.cc) found it.
std::string KindOf(const ConstraintSpec& c) { return c.kind; }

void ReadSpring(const ReferenceMapper& base, const std::optional<ForceSpec>& spring,
                problems::CollocationCase* c) {
  if (!spring) return;
  base.Expect(spring->damping == 0.0, spring->path + ".damping",
              "the reference's torsional spring has no damping");
  base.Expect(spring->rest_angle == 0.0, spring->path + ".rest_angle",
              "the reference's torsional spring is at rest at angle 0");
  c->spring_k = spring->stiffness;
}

// A variable is the spring's stiffness, and nothing else: the file read again with the
// variable's tangent changes exactly that number, by 1 per unit.
void ReadVariables(const LoadedProblem& p, const ReferenceMapper& base,
                   const std::optional<ForceSpec>& spring, CollocationMapping* m) {
  for (const VariableSpec& v : p.spec.variables) {
    const std::string role = spring ? "the stiffness of '" + spring->path + "'"
                                    : "the stiffness of a torsional spring ground-" +
                                          p.spec.bodies.at(0).name + " (the file has none)";
    base.Expect(m->stiffness_variable.empty(), v.path,
                "the reference has one design variable, " + role);
    std::map<std::string, double> tangents;
    ParseOptions o;
    o.tangent_of = v.name;
    o.tangents = &tangents;
    ParseProblemWith(p.tree, p.spec.file, o);
    const std::string stiffness = spring ? spring->path + ".stiffness" : "";
    bool found = false;
    for (const auto& [path, d] : tangents) {
      if (d == 0.0) continue;
      base.Expect(path == stiffness && d == 1.0, v.path,
                  "the reference optimises a variable only as " + role + "; '" + v.name +
                      "' changes " + path);
      found = true;
    }
    base.Expect(found && spring->stiffness == v.start, v.path,
                "the reference optimises a variable only as " + role);
    problems::CollocationCase& c = m->problem;
    c.free_k = true;
    c.spring_k = v.start;
    c.k_lower = v.lower;
    c.k_upper = v.upper;
    m->stiffness_variable = v.name;
  }
}

void ReadControlBounds(const ProblemSpec& s, const ReferenceMapper& base,
                       problems::CollocationCase* c) {
  const Eigen::VectorXd& lo = s.control.lower;
  const Eigen::VectorXd& up = s.control.upper;
  bool bounded = false;
  for (Eigen::Index j = 0; j < lo.size(); ++j)
    bounded = bounded || std::isfinite(lo[j]) || std::isfinite(up[j]);
  if (!bounded) return;
  for (Eigen::Index j = 0; j < lo.size(); ++j)
    base.Expect(std::isfinite(up[j]) && lo[j] == -up[j] && up[j] == up[0], "control.bounds",
                "the reference bounds every input by the same |u| <= b");
  c->control_bound = up[0];
}

void ReadConstraints(const ProblemSpec& s, const CollocationMapper& mapper,
                     CollocationMapping* m) {
  problems::CollocationCase& c = m->problem;
  const std::vector<std::string> state = mapper.MinimalState();
  std::vector<std::string> owner(state.size());
  bool terminal = false, path = false;
  for (const ConstraintSpec& spec : s.constraints) {
    const std::string kind = KindOf(spec);
    if (kind == "terminal") {
      const CollocationConstraintMap t = mapper.Terminal(spec);
      if (!owner[t.index].empty())
        mapper.Fail(spec.path, "imposes '" + state[t.index] + "' again (" + owner[t.index] +
                                   "): dependent terminal equalities");
      owner[t.index] = spec.path;
      if (!terminal) c.terminal_state = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(state.size()));
      c.terminal_state[t.index] = (t.lower - t.b) / t.a;
      terminal = true;
      m->constraints.push_back(t);
    } else if (kind == "path") {
      if (path) mapper.Fail(spec.path, "the reference has one path constraint");
      const CollocationConstraintMap f = mapper.Path(spec);
      c.force_bound = ((f.a > 0.0 ? f.upper : f.lower) - f.b) / f.a;
      path = true;
      m->constraints.push_back(f);
    } else {
      mapper.Fail(spec.path, "the reference has no " + kind + " constraints");
    }
  }
  if (!terminal) return;
  for (size_t i = 0; i < state.size(); ++i)
    if (owner[i].empty())
      mapper.Fail("constraints", "the reference imposes terminal equalities on all of " +
                                     QuotedList(state) + " or on none; none is on '" + state[i] +
                                     "'");
}

}  // namespace

bool NeedsCollocationReference(const ProblemSpec& s) {
  bool bounded = false;
  for (Eigen::Index j = 0; j < s.control.lower.size(); ++j)
    bounded = bounded || std::isfinite(s.control.lower[j]) || std::isfinite(s.control.upper[j]);
  return !s.constraints.empty() || !s.variables.empty() || s.free_final_time || bounded ||
         s.final_time_weight > 0.0;
}

CollocationMapping BuildCollocationCase(const LoadedProblem& p) {
  const ProblemSpec& s = p.spec;
  if (s.reference_model.empty())
    throw common::InputError(s.file, "names no minimal-coordinate model (reference.model)");
  ProblemSpec reduced = s;
  const std::optional<ForceSpec> spring = TakeGroundSpring(s, &reduced);
  const ReferenceMapper base(reduced);
  const bool pendulum = s.reference_model == "pendulum";
  base.Expect(pendulum || s.reference_model == "manipulator", "reference.model",
              "the reference of a problem with constraints, variables, control bounds or a free "
              "tf has the models 'pendulum' and 'manipulator'");
  const problems::ReferenceProblem r = base.Build();
  CollocationMapping m;
  problems::CollocationCase& c = m.problem;
  c.id = s.name;
  c.family = pendulum ? problems::CollocationFamily::kPendulum
                      : problems::CollocationFamily::kTwoLinkArm;
  c.pd.mass = r.pd.mass;
  c.pd.half_length = r.pd.half_length;
  c.mp.m1 = r.mp.m1;
  c.mp.l1 = r.mp.l1;
  c.mp.m2 = r.mp.m2;
  c.mp.l2 = r.mp.l2;
  c.gravity = r.gravity;
  c.x0 = r.x0;
  c.tf = r.tf;
  c.control_weight = r.control_weight;
  c.lambda_weight = r.lambda_weight;
  c.alpha = r.alpha;
  c.beta = r.beta;
  c.theta_target = r.theta_target;
  c.free_tf = s.free_final_time;
  c.tf_lower = s.tf_lower;
  c.tf_upper = s.tf_upper;
  c.tf_weight = s.final_time_weight;
  ReadSpring(base, spring, &c);
  ReadVariables(p, base, spring, &m);
  ReadControlBounds(s, base, &c);
  ReadConstraints(s, CollocationMapper(p, reduced), &m);
  try {
    c.Validate();
  } catch (const common::InputError& e) {
    throw common::InputError(s.file, std::string("the reference cannot solve it: ") + e.what());
  }
  return m;
}

}  // namespace apps
