#include "apps/problem_builder.h"

#include "apps/model_builder.h"
#include "apps/suggest.h"
#include "common/input_error.h"

namespace apps {
namespace {

struct Selected {
  std::vector<int> indices;
  std::vector<double> weights, targets;
};

Selected SelectByName(const CostTermSpec& term, const std::vector<std::string>& names) {
  Selected s;
  for (size_t i = 0; i < term.names.size(); ++i) {
    s.indices.push_back(IndexOf(names, term.names[i]));
    s.weights.push_back(term.weights[i]);
    s.targets.push_back(term.targets[i]);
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

}  // namespace apps
