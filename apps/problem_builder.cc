#include "apps/problem_builder.h"

#include <initializer_list>
#include <set>

#include "apps/constraint_tangent.h"
#include "apps/model_builder.h"
#include "apps/suggest.h"
#include "common/input_error.h"

namespace apps {
namespace {

struct Selected {
  std::vector<int> indices;
  std::vector<double> weights, targets;
  std::vector<int> names;  // the term's name each entry comes from
};

Selected SelectByName(const CostTermSpec& term, const std::vector<std::string>& names) {
  Selected s;
  for (size_t i = 0; i < term.names.size(); ++i) {
    s.indices.push_back(IndexOf(names, term.names[i]));
    s.weights.push_back(term.weights[i]);
    s.targets.push_back(term.targets[i]);
    s.names.push_back(static_cast<int>(i));
  }
  return s;
}

// Multipliers of the named joints (all of each, or the listed components).
Selected SelectReactions(const ProblemSpec& spec, const CostTermSpec& term,
                         const dae::DescriptorModel& model) {
  Selected s;
  for (size_t i = 0; i < term.names.size(); ++i) {
    int k = 0;
    while (k < model.num_constraints() && model.constraint(k).name() != term.names[i]) ++k;
    const std::vector<std::string> suffixes = model.constraint(k).multiplier_suffixes();
    for (const std::string& c : term.components) {
      if (IndexOf(suffixes, c) < 0) {
        throw common::InputError(spec.file + ": " + term.path + ".components",
                              "joint '" + term.names[i] + "' has no multiplier '" + c + "'" +
                                  DidYouMean(c, suffixes) + "; its multipliers: " +
                                  QuotedList(suffixes));
      }
    }
    for (size_t m = 0; m < suffixes.size(); ++m) {
      if (!term.components.empty() && IndexOf(term.components, suffixes[m]) < 0) continue;
      s.indices.push_back(model.constraint_offset(k) + static_cast<int>(m));
      s.weights.push_back(term.weights[i]);
      s.targets.push_back(0.0);
      s.names.push_back(static_cast<int>(i));
    }
  }
  return s;
}

Eigen::VectorXd ToVector(const std::vector<double>& v) {
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

// g(q, v) of a constraint expression (ConstraintSpec's slots), its gradient by one dual
// evaluation per state entry.
ocp::TerminalFunction TerminalFunction(const ConstraintSpec& c, double tf) {
  return [code = c.code, constants = c.constants, tf](const Eigen::VectorXd& q,
                                                      const Eigen::VectorXd& v,
                                                      Eigen::VectorXd* g_q, Eigen::VectorXd* g_v) {
    const int nq = static_cast<int>(q.size()), n = 2 * nq;
    std::vector<double> slots(n + 1 + constants.size());
    for (int k = 0; k < nq; ++k) {
      slots[k] = q[k];
      slots[nq + k] = v[k];
    }
    slots[n] = tf;
    for (size_t i = 0; i < constants.size(); ++i) slots[n + 1 + i] = constants[i];
    if (g_q || g_v) {
      std::vector<design::Dual> duals(slots.begin(), slots.end());
      Eigen::VectorXd grad(n);
      for (int k = 0; k < n; ++k) {
        duals[k].d = 1.0;
        grad[k] = code->Evaluate(duals.data()).d;
        duals[k].d = 0.0;
      }
      if (g_q) *g_q = grad.head(nq);
      if (g_v) *g_v = grad.tail(nq);
    }
    return code->Evaluate(slots.data());
  };
}

// Where each variable slot of a path constraint expression (ConstraintSpec's slot_names) reads
// its value. Throws common::InputError for a multiplier name the model does not have.
enum class Source { kQ, kV, kLambda, kU, kT };
struct PathSlot {
  Source source;
  int index;
};

std::vector<PathSlot> PathSlots(const ProblemSpec& spec, const ConstraintSpec& c,
                                const dae::DescriptorModel& model) {
  std::vector<PathSlot> slots;
  const std::vector<std::string> q = model.coordinate_names(), v = model.velocity_names(),
                                 l = model.multiplier_names(), u = model.input_names();
  for (const std::string& name : c.slot_names) {
    if (name == "t") {
      slots.push_back({Source::kT, 0});
    } else if (IndexOf(q, name) >= 0) {
      slots.push_back({Source::kQ, IndexOf(q, name)});
    } else if (IndexOf(v, name) >= 0) {
      slots.push_back({Source::kV, IndexOf(v, name)});
    } else if (IndexOf(u, name) >= 0) {
      slots.push_back({Source::kU, IndexOf(u, name)});
    } else if (IndexOf(l, name) >= 0) {
      slots.push_back({Source::kLambda, IndexOf(l, name)});
    } else {
      throw common::InputError(spec.file + ": " + c.path + "." + c.kind,
                               "'" + name + "' is no multiplier of the model" +
                                   DidYouMean(name, l) + "; its multipliers: " + QuotedList(l));
    }
  }
  return slots;
}

template <class T>
std::vector<T> SlotValues(const std::vector<PathSlot>& slots, const std::vector<double>& constants,
                          double t, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                          const Eigen::VectorXd& lambda, const Eigen::VectorXd& u) {
  const size_t n = slots.size();
  std::vector<T> values(n + constants.size());
  for (size_t k = 0; k < n; ++k) {
    const PathSlot& s = slots[k];
    values[k] = s.source == Source::kQ ? q[s.index] : s.source == Source::kV ? v[s.index]
              : s.source == Source::kLambda ? lambda[s.index]
              : s.source == Source::kU ? u[s.index] : t;
  }
  for (size_t i = 0; i < constants.size(); ++i) values[n + i] = constants[i];
  return values;
}

// g(t, q, v, lambda, u) of a path constraint expression, its gradient by one dual evaluation
// per variable slot.
ocp::PointFunction PathFunction(const ProblemSpec& spec, const ConstraintSpec& c,
                                const dae::DescriptorModel& model) {
  return [code = c.code, constants = c.constants, slots = PathSlots(spec, c, model)](
             double t, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
             const Eigen::VectorXd& lambda, const Eigen::VectorXd& u, Eigen::VectorXd* g_q,
             Eigen::VectorXd* g_v, Eigen::VectorXd* g_lambda, Eigen::VectorXd* g_u) {
    const int n = static_cast<int>(slots.size());
    const std::vector<double> values = SlotValues<double>(slots, constants, t, q, v, lambda, u);
    if (g_q) g_q->setZero(q.size());
    if (g_v) g_v->setZero(v.size());
    if (g_lambda) g_lambda->setZero(lambda.size());
    if (g_u) g_u->setZero(u.size());
    if (g_q || g_v || g_lambda || g_u) {
      std::vector<design::Dual> duals(values.begin(), values.end());
      for (int k = 0; k < n; ++k) {
        const PathSlot& s = slots[k];
        Eigen::VectorXd* out = s.source == Source::kQ ? g_q : s.source == Source::kV ? g_v
                             : s.source == Source::kLambda ? g_lambda
                             : s.source == Source::kU ? g_u : nullptr;
        if (!out) continue;
        duals[k].d = 1.0;
        (*out)[s.index] += code->Evaluate(duals.data()).d;
        duals[k].d = 0.0;
      }
    }
    return code->Evaluate(values.data());
  };
}

// The derivative of a path expression at a fixed point with the t slots' derivative dt and the
// constants' dc (the variable slots' zero); null when neither moves.
ocp::PointPartial PathPartial(const ProblemSpec& spec, const ConstraintSpec& c,
                              const dae::DescriptorModel& model, double dt,
                              std::vector<double> dc) {
  const std::vector<PathSlot> slots = PathSlots(spec, c, model);
  bool moves = false;
  for (const PathSlot& s : slots) moves = moves || (s.source == Source::kT && dt != 0.0);
  for (double d : dc) moves = moves || d != 0.0;
  if (!moves) return nullptr;
  return [code = c.code, constants = c.constants, slots, dt, dc = std::move(dc)](
             double t, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
             const Eigen::VectorXd& lambda, const Eigen::VectorXd& u) {
    std::vector<design::Dual> values =
        SlotValues<design::Dual>(slots, constants, t, q, v, lambda, u);
    for (size_t k = 0; k < slots.size(); ++k)
      if (slots[k].source == Source::kT) values[k].d = dt;
    for (size_t i = 0; i < dc.size(); ++i) values[slots.size() + i].d = dc[i];
    return code->Evaluate(values.data()).d;
  };
}

}  // namespace

ocp::Problem BuildProblem(const ProblemSpec& spec,
                          std::shared_ptr<const dae::DescriptorModel> model) {
  ocp::Problem p;
  p.name = spec.name;
  p.description = spec.description;
  p.model = model;
  p.t0 = spec.t0;
  p.tf = spec.tf;
  HeldIndices(spec, &p.held_q, &p.held_v);
  p.max_initial_correction = spec.initial_state.max_correction;
  p.control.kind = spec.control.kind;
  p.control.intervals = spec.control.intervals;
  p.control.initial_coefficients = spec.control.initial_coefficients;
  p.control.lower = spec.control.lower;
  p.control.upper = spec.control.upper;
  p.final_time_weight = spec.final_time_weight;

  for (const CostTermSpec& term : spec.running_cost) {
    ocp::RunningTerm r;
    r.name = term.path;
    Selected s;
    switch (term.kind) {
      case CostKind::kControl:
        r.variable = ocp::Variable::kControl;
        s = SelectByName(term, spec.InputNames());
        break;
      case CostKind::kReaction:
        r.variable = ocp::Variable::kMultiplier;
        s = SelectReactions(spec, term, *model);
        break;
      case CostKind::kPosition:
        r.variable = ocp::Variable::kCoordinate;
        s = SelectByName(term, spec.CoordinateNames());
        break;
      case CostKind::kVelocity:
        r.variable = ocp::Variable::kVelocity;
        s = SelectByName(term, spec.VelocityNames());
        break;
    }
    r.indices = s.indices;
    r.weights = ToVector(s.weights);
    r.targets = ToVector(s.targets);
    p.running_cost.push_back(r);
  }
  for (const CostTermSpec& term : spec.terminal_cost) {
    ocp::TerminalTerm h;
    h.name = term.path;
    const bool position = term.kind == CostKind::kPosition;
    h.variable = position ? ocp::Variable::kCoordinate : ocp::Variable::kVelocity;
    const Selected s =
        SelectByName(term, position ? spec.CoordinateNames() : spec.VelocityNames());
    h.indices = s.indices;
    h.weights = ToVector(s.weights);
    h.targets = ToVector(s.targets);
    p.terminal_cost.push_back(h);
  }
  for (const ConstraintSpec& c : spec.constraints) {
    if (c.kind == "integral") {
      ocp::IntegralConstraint ic;
      ic.name = c.name;
      ic.g = [f = PathFunction(spec, c, *model)](
                 const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                 const Eigen::VectorXd& lambda, const Eigen::VectorXd& u, Eigen::VectorXd* g_q,
                 Eigen::VectorXd* g_v, Eigen::VectorXd* g_lambda, Eigen::VectorXd* g_u) {
        return f(0.0, q, v, lambda, u, g_q, g_v, g_lambda, g_u);  // the reader refuses t
      };
      ic.lower = c.lower;
      ic.upper = c.upper;
      p.integral_constraints.push_back(ic);
      continue;
    }
    if (c.kind == "path") {
      ocp::PathConstraint pc;
      pc.name = c.name;
      pc.g = PathFunction(spec, c, *model);
      pc.g_t = PathPartial(spec, c, *model, 1.0, std::vector<double>(c.constants.size(), 0.0));
      pc.lower = c.lower;
      pc.upper = c.upper;
      pc.grid = c.grid;
      pc.aggregate_rho = c.aggregate_rho;
      pc.windows = c.windows;
      p.path_constraints.push_back(pc);
      continue;
    }
    ocp::TerminalConstraint t;
    t.name = c.name;
    t.g = TerminalFunction(c, spec.tf);
    t.lower = c.lower;
    t.upper = c.upper;
    p.terminal_constraints.push_back(t);
  }
  WithFile(spec.file, [&]() { p.Validate(); });
  return p;
}

namespace {

// The derivatives by path, each looked up marked as used (what is left over is a number the
// tangent does not cover).
class PathTangents {
 public:
  explicit PathTangents(const std::map<std::string, double>& d) : d_(d) {}
  double operator()(const std::string& path) {
    used_.insert(path);
    const auto it = d_.find(path);
    return it == d_.end() ? 0.0 : it->second;
  }
  Eigen::Vector2d Vector(const std::string& path) {
    return Eigen::Vector2d((*this)(path + ".0"), (*this)(path + ".1"));
  }
  // The first path with a nonzero derivative that was not looked up and does not start with
  // one of `ignored` (numbers that do not enter J), or "".
  std::string Uncovered(const std::vector<std::string>& ignored) const {
    for (const auto& [path, value] : d_) {
      if (value == 0.0 || used_.count(path)) continue;
      bool skip = false;
      for (const std::string& prefix : ignored) skip = skip || path.rfind(prefix, 0) == 0;
      if (!skip) return path;
    }
    return "";
  }

 private:
  const std::map<std::string, double>& d_;
  std::set<std::string> used_;
};

Eigen::VectorXd Stack(std::initializer_list<Eigen::VectorXd> parts) {
  Eigen::Index n = 0;
  for (const Eigen::VectorXd& v : parts) n += v.size();
  Eigen::VectorXd out(n);
  n = 0;
  for (const Eigen::VectorXd& v : parts) {
    out.segment(n, v.size()) = v;
    n += v.size();
  }
  return out;
}

Eigen::VectorXd Scalar(double x) { return Eigen::VectorXd::Constant(1, x); }

void JointTangents(const ProblemSpec& spec, PathTangents& d, dae::ModelTangent* t) {
  for (size_t k = 0; k < spec.joints.size(); ++k) {
    const JointSpec& j = spec.joints[k];
    switch (j.type) {
      case JointType::kRevolute:
        t->constraints[k] = Stack({d.Vector(j.path + ".point"), d.Vector(j.path + ".other_point")});
        break;
      case JointType::kTranslational:
        break;  // no numbers: a moving one is left uncovered
      case JointType::kLinear: {
        Eigen::VectorXd dn(j.terms.size() + 1);
        for (size_t i = 0; i < j.terms.size(); ++i)
          dn[i] = d(j.path + ".terms." + j.terms[i].coordinate);
        dn[j.terms.size()] = d(j.path + ".constant");
        t->constraints[k] = dn;
        break;
      }
    }
  }
}

void ForceTangents(const ProblemSpec& spec, PathTangents& d, dae::ModelTangent* t) {
  for (size_t k = 0; k < spec.forces.size(); ++k) {
    const ForceSpec& f = spec.forces[k];
    const Eigen::VectorXd points =
        Stack({d.Vector(f.path + ".point"), d.Vector(f.path + ".other_point")});
    switch (f.type) {
      case ForceType::kSpring:
        t->forces[k] = Stack({points, Scalar(d(f.path + ".stiffness")),
                              Scalar(d(f.path + ".rest_length"))});
        break;
      case ForceType::kDamper:
        t->forces[k] = Stack({points, Scalar(d(f.path + ".damping"))});
        break;
      case ForceType::kTorsional:
        t->forces[k] = Stack({Scalar(d(f.path + ".stiffness")), Scalar(d(f.path + ".rest_angle")),
                              Scalar(d(f.path + ".damping"))});
        break;
    }
  }
}

template <class Term>
void CostTangents(const std::vector<CostTermSpec>& specs, const std::vector<Term>& terms,
                  const std::vector<std::vector<int>>& sources, PathTangents& d,
                  std::vector<ocp::CostTermTangent>* out) {
  out->resize(terms.size());
  for (size_t k = 0; k < terms.size(); ++k) {
    const std::vector<int>& source = sources[k];
    ocp::CostTermTangent& t = (*out)[k];
    t.weights.resize(source.size());
    t.targets.resize(source.size());
    for (size_t e = 0; e < source.size(); ++e) {
      t.weights[e] = d(specs[k].weight_paths[source[e]]);
      t.targets[e] = d(specs[k].target_paths[source[e]]);
    }
  }
}

// The explicit derivatives of the path and integral constraints along the variable: their
// expressions with the constants seeded (1 for the variable itself, else the recorded
// derivative of the parameter behind it), their bounds' recorded derivatives.
void PointConstraintTangents(const ProblemSpec& spec, const dae::DescriptorModel& model,
                             PathTangents& d, const std::string& variable,
                             ocp::ProblemTangent* t) {
  t->path_constraints.clear();
  t->integral_constraints.clear();
  for (const ConstraintSpec& c : spec.constraints) {
    if (c.kind == "terminal") continue;
    std::vector<double> dc;
    for (const std::string& name : c.constant_names)
      dc.push_back(name == variable ? 1.0 : d("parameters." + name));
    ocp::PointConstraintTangent pt;
    pt.g = PathPartial(spec, c, model, 0.0, dc);
    const double equals = d(c.path + ".equals");
    pt.lower = equals + d(c.path + ".lower");
    pt.upper = equals + d(c.path + ".upper");
    (c.kind == "path" ? t->path_constraints : t->integral_constraints).push_back(pt);
  }
}

}  // namespace

ocp::ProblemTangent BuildProblemTangent(const ProblemSpec& spec, const ocp::Problem& problem,
                                        const std::map<std::string, double>& tangents,
                                        const std::string& variable) {
  PathTangents d(tangents);
  ocp::ProblemTangent t = ocp::ZeroProblemTangent(problem);
  for (size_t i = 0; i < spec.bodies.size(); ++i) {
    const BodySpec& b = spec.bodies[i];
    t.model.mass_diagonal.segment<2>(3 * i).setConstant(d(b.path + ".mass"));
    t.model.mass_diagonal[3 * i + 2] = d(b.path + ".inertia");
    t.q0.segment<2>(3 * i) = d.Vector(b.path + ".position");
    t.q0[3 * i + 2] = d(b.path + ".angle");
    t.v0.segment<2>(3 * i) = d.Vector(b.path + ".velocity");
    t.v0[3 * i + 2] = d(b.path + ".angular_velocity");
  }
  t.model.gravity = d.Vector("gravity");
  JointTangents(spec, d, &t.model);
  ForceTangents(spec, d, &t.model);
  std::vector<std::vector<int>> running_sources, terminal_sources;
  for (const CostTermSpec& term : spec.running_cost) {
    running_sources.push_back(term.kind == CostKind::kReaction
                                  ? SelectReactions(spec, term, *problem.model).names
                                  : SelectByName(term, term.names).names);
  }
  for (const CostTermSpec& term : spec.terminal_cost)
    terminal_sources.push_back(SelectByName(term, term.names).names);
  CostTangents(spec.running_cost, problem.running_cost, running_sources, d, &t.running);
  CostTangents(spec.terminal_cost, problem.terminal_cost, terminal_sources, d, &t.terminal);
  t.terminal_constraints =
      ConstraintTangents(spec, [&d](const std::string& path) { return d(path); }, variable);
  PointConstraintTangents(spec, *problem.model, d, variable, &t);
  // A translational joint keeps the relative angle the file starts with: a variable that moves
  // those angles moves the joint.
  for (const JointSpec& j : spec.joints) {
    if (j.type != JointType::kTranslational) continue;
    for (const std::string& body : {j.body, j.other}) {
      const int i = IndexOf(spec.BodyNames(), body);
      if (i >= 0 && t.q0[3 * i + 2] != 0.0)
        throw common::InputError(spec.file + ": " + j.path,
                                 "variable '" + variable + "' moves the initial angle of '" +
                                     body + "', which this translational joint keeps; "
                                     "sensitivities of translational joints are not implemented");
    }
  }
  const std::string uncovered =
      d.Uncovered({"parameters.", "variables.", "solver.", "control.initial_guess",
                   "control.intervals", "initial_state.", "reference.", "description", "name"});
  if (!uncovered.empty())
    throw common::InputError(spec.file + ": " + uncovered,
                             "depends on variable '" + variable +
                                 "', and the sensitivities do not cover this entry (translational "
                                 "joints, the horizon and the control bounds must not depend on a "
                                 "design variable)");
  return t;
}

}  // namespace apps
