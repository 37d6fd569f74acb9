#include "apps/option_tables.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "apps/suggest.h"

namespace apps {
namespace {

using Json = nlohmann::json;

Json FiniteOrNull(double x) { return std::isfinite(x) ? Json(x) : Json(); }

// ---- Field builders: one per kind of value, each a validator with its words for the reference.

// An integer member (int or long) read as an integer >= min_value (and <= max_value when given).
template <typename O, typename M>
OptionField<O> Integer(const char* key, M O::*member, int min_value, const char* doc,
                       int max_value = 0, const char* max_reason = "") {
  std::string value = "integer >= " + std::to_string(min_value);
  if (max_value > 0) value = "integer in " + std::to_string(min_value) + ".." + std::to_string(max_value);
  return {key, value, doc,
          [member, min_value, max_value, max_reason](const SpecNode& n, O* o) {
            const int v = n.Integer(min_value);
            if (max_value > 0 && v > max_value) {
              n.Fail("must be at most " + std::to_string(max_value) + std::string(max_reason) +
                     ", got " + std::to_string(v));
            }
            o->*member = static_cast<M>(v);
          },
          [member](const O& o) { return Json(o.*member); }};
}

template <typename O>
OptionField<O> Positive(const char* key, double O::*member, const char* doc) {
  return {key, "number > 0", doc,
          [member](const SpecNode& n, O* o) { o->*member = n.Positive(); },
          [member](const O& o) { return FiniteOrNull(o.*member); }};
}

template <typename O>
OptionField<O> NonNegative(const char* key, double O::*member, const char* doc) {
  return {key, "number >= 0", doc,
          [member](const SpecNode& n, O* o) { o->*member = n.NonNegative(); },
          [member](const O& o) { return FiniteOrNull(o.*member); }};
}

// A number in an interval; `open_low` / `open_high` say whether the ends are excluded.
template <typename O>
OptionField<O> Interval(const char* key, double O::*member, double low, bool open_low,
                        double high, bool open_high, const char* doc) {
  const std::string range = std::string(open_low ? "(" : "[") + FormatNumber(low) + ", " +
                            FormatNumber(high) + (open_high ? ")" : "]");
  return {key, "number in " + range, doc,
          [member, low, open_low, high, open_high, range](const SpecNode& n, O* o) {
            const double v = n.Number();
            const bool inside = (open_low ? v > low : v >= low) && (open_high ? v < high : v <= high);
            if (!inside) n.Fail("must be in " + range + ", got " + FormatNumber(v));
            o->*member = v;
          },
          [member](const O& o) { return FiniteOrNull(o.*member); }};
}

template <typename O>
OptionField<O> Boolean(const char* key, bool O::*member, const char* doc) {
  return {key, "true, false", doc, [member](const SpecNode& n, O* o) { o->*member = n.Bool(); },
          [member](const O& o) { return Json(o.*member); }};
}

// An enum member written by name: `names` in the order shown, `parse` / `name` convert.
template <typename O, typename E>
OptionField<O> Choice(const char* key, E O::*member, std::vector<std::string> names,
                      bool (*parse)(const std::string&, E*), const char* (*name)(E),
                      const char* what, const char* doc) {
  std::string value;
  for (const std::string& n : names) value += (value.empty() ? "" : ", ") + n;
  return {key, value, doc,
          [member, names, parse, what](const SpecNode& n, O* o) {
            const std::string text = n.String();
            if (!parse(text, &(o->*member))) {
              n.Fail("unknown " + std::string(what) + " '" + text + "'" + DidYouMean(text, names) +
                     "; known: " + QuotedList(names));
            }
          },
          [member, name](const O& o) { return Json(name(o.*member)); }};
}

// The reference's rendering of a default: null (an infinite limit) is "none".
std::string DefaultText(const Json& j) {
  if (j.is_null()) return "none";
  if (j.is_string()) return j.get<std::string>();
  if (j.is_number_float()) return FormatNumber(j.get<double>());
  return j.dump();
}

template <typename Options>
void AppendTable(const FieldTable<Options>& table, const std::string& prefix,
                 std::ostringstream* out) {
  const Options defaults;
  *out << "| key | value | default | meaning |\n|---|---|---|---|\n";
  for (const OptionField<Options>& f : table) {
    *out << "| `" << prefix << f.key << "` | " << f.value << " | "
         << DefaultText(f.echo(defaults)) << " | " << f.doc << " |\n";
  }
}

}  // namespace

const FieldTable<ocp::MinimizerOptions>& MinimizerFields() {
  using O = ocp::MinimizerOptions;
  static const FieldTable<O> table = {
      Choice<O>("method", &O::method,
                {"lbfgs", "sweep", "newton-cg", "ipopt", "gradient_projection"}, ocp::ParseMethod,
                ocp::MethodName, "method",
                "projected L-BFGS, Suh's sweep, or truncated Newton with a trust region; for "
                "problems with constraints IPOPT or the gradient projection (the default there: "
                "ipopt)"),
      Integer<O>("max_iterations", &O::max_iterations, 0,
                 "accepted steps at most; 0 only evaluates the initial guess"),
      Integer<O>("max_evaluations", &O::max_evaluations, 1,
                 "evaluations of J at most (line-search trials and Hessian products included)"),
      NonNegative<O>("gradient_tolerance", &O::gradient_tolerance,
                     "converged when the relative stationarity norm falls to this"),
      NonNegative<O>("cost_tolerance", &O::cost_tolerance,
                     "converged when a step changes J by at most this times max(1, abs(J))"),
      Positive<O>("constraint_tolerance", &O::constraint_tolerance,
                  "ipopt, gradient_projection: largest constraint violation accepted as feasible"),
      Positive<O>("time_limit", &O::time_limit_seconds,
                  "wall-clock limit of the whole solve in seconds"),
      Integer<O>("lbfgs_memory", &O::lbfgs_memory, 1, "L-BFGS: (s, y) pairs kept", 1000),
      Integer<O>("gauss_newton_interval", &O::gauss_newton_interval, 0,
                 "L-BFGS, Newton-CG: rebuild the Gauss-Newton model of the terminal penalties "
                 "every that many iterations (one backward solve per terminal residual); 0: off"),
      Interval<O>("line_search_sufficient_decrease", &O::line_search_sufficient_decrease, 0.0,
                  true, 0.5, true, "Wolfe constant c1 of the line search"),
      Interval<O>("line_search_curvature", &O::line_search_curvature, 0.0, true, 1.0, true,
                  "Wolfe constant c2 of the line search (above c1)"),
      Integer<O>("line_search_max_evaluations", &O::line_search_max_evaluations, 1,
                 "trials per line search (and per Newton-CG trust-region iteration)"),
      Interval<O>("line_search_cost_noise", &O::line_search_cost_noise, 0.0, false, 1.0, true,
                  "relative noise of J: closer values are compared by their slopes"),
      Positive<O>("sweep_relaxation", &O::sweep_relaxation,
                  "sweep: the initial and largest relaxation omega"),
      Integer<O>("sweep_max_halvings", &O::sweep_max_halvings, 0,
                 "sweep: halvings of omega within one iteration before giving up"),
      Integer<O>("sweep_anderson_memory", &O::sweep_anderson_memory, 0,
                 "sweep: Anderson acceleration over that many sweeps; 0: the plain sweep", 100),
      Boolean<O>("sweep_adaptive_relaxation", &O::sweep_adaptive_relaxation,
                 "sweep: choose omega from J's curvature; false: only halve it"),
      Integer<O>("newton_cg_max_cg_iterations", &O::newton_cg_max_cg_iterations, 1,
                 "Newton-CG: CG iterations (Hessian-vector products) per step"),
      Interval<O>("newton_cg_max_forcing", &O::newton_cg_max_forcing, 0.0, true, 1.0, true,
                  "Newton-CG: largest forcing term eta of the CG stopping test"),
      Interval<O>("newton_cg_difference_step", &O::newton_cg_difference_step, 0.0, true, 0.1,
                  false, "Newton-CG: relative step of Hessian-vector products by differences"),
      Boolean<O>("newton_cg_central_differences", &O::newton_cg_central_differences,
                 "Newton-CG: central instead of forward differences (two gradients a product)"),
  };
  return table;
}

const FieldTable<ocp::ContinuationOptions>& ContinuationFields() {
  using O = ocp::ContinuationOptions;
  static const FieldTable<O> table = {
      Boolean<O>("accuracy_continuation", &O::accuracy_continuation,
                 "first minimise at the loose continuation_rtol, then at the integrator's rtol"),
      Positive<O>("continuation_rtol", &O::continuation_rtol,
                  "integrator rtol of the loose stage (atol scaled alike)"),
      Positive<O>("continuation_gradient_tolerance", &O::continuation_gradient_tolerance,
                  "relative stationarity norm that ends the loose stage"),
      Integer<O>("mesh_continuation_intervals", &O::mesh_continuation_intervals, 0,
                 "first minimise on that many control intervals; 0: off"),
      Positive<O>("mesh_continuation_gradient_tolerance",
                  &O::mesh_continuation_gradient_tolerance,
                  "relative stationarity norm that ends the coarse-grid stage"),
  };
  return table;
}

const FieldTable<dae::IntegratorOptions>& IntegratorFields() {
  using O = dae::IntegratorOptions;
  static const FieldTable<O> table = {
      Choice<O>("formulation", &O::formulation, {"ggl", "index3"}, dae::ParseFormulation,
                dae::FormulationName, "formulation",
                "stabilised index 2 (Gear-Gupta-Leimkuhler) or index 3"),
      Positive<O>("rtol", &O::rtol, "relative tolerance of every forward and backward solve"),
      Positive<O>("atol", &O::atol, "absolute tolerance (on q; v and multipliers scaled alike)"),
      Integer<O>("max_steps", &O::max_steps, 1, "integrator steps per segment at most"),
      NonNegative<O>("initial_step", &O::initial_step, "first step; 0: chosen by IDAS"),
      Integer<O>("max_order", &O::max_order, 1, "highest BDF order", 5, " (BDF)"),
      Boolean<O>("restart_at_continuous_nodes", &O::restart_at_continuous_breakpoints,
                 "restart at every control node; false: integrate across those where u is "
                 "continuous"),
      Integer<O>("checkpoint_steps", &O::checkpoint_steps, 1,
                 "steps between adjoint checkpoints (IDAS keeps that many points per segment)"),
  };
  return table;
}

const FieldTable<ocp::TranscriptionOptions>& TranscriptionFields() {
  using O = ocp::TranscriptionOptions;
  static const FieldTable<O> table = {
      Choice<O>("transcription", &O::transcription, {"shooting", "collocation"},
                ocp::ParseTranscription, ocp::TranscriptionName, "transcription",
                "single shooting on IDAS with the adjoint gradient (the method above), or the "
                "lifted transcription: Radau IIA collocation of the GGL DAE, solved by IPOPT "
                "with exact derivatives (docs/lifted-transcription.md)"),
  };
  return table;
}

const FieldTable<ocp::collocation::CollocationOptions>& CollocationFields() {
  using O = ocp::collocation::CollocationOptions;
  static const FieldTable<O> table = {
      Integer<O>("collocation_subintervals", &O::subintervals, 1,
                 "collocation: Radau IIA mesh intervals per control interval"),
      Positive<O>("collocation_tolerance", &O::tolerance,
                  "collocation: IPOPT's scaled KKT and constraint-violation tolerance"),
      NonNegative<O>("collocation_refinement_tolerance", &O::refinement_tolerance,
                     "collocation: refine the mesh until the NLP's J and the J of its control "
                     "re-simulated by IDAS agree to this relative tolerance (0: no refinement)"),
      Integer<O>("collocation_max_refinements", &O::max_refinements, 0,
                 "collocation: at most this many refinements of the mesh"),
      Integer<O>("collocation_max_subintervals", &O::max_subintervals, 1,
                 "collocation: at most this many mesh intervals per control interval"),
  };
  return table;
}

std::vector<std::string> SolverSectionKeys() {
  std::vector<std::string> keys = FieldKeys(MinimizerFields());
  for (const std::string& k : FieldKeys(ContinuationFields())) keys.push_back(k);
  for (const std::string& k : FieldKeys(TranscriptionFields())) keys.push_back(k);
  for (const std::string& k : FieldKeys(CollocationFields())) keys.push_back(k);
  keys.push_back("integrator");
  return keys;
}

std::string OptionsReference() {
  std::ostringstream out;
  out << "The minimiser (`ocp::MinimizerOptions`):\n\n";
  AppendTable(MinimizerFields(), "", &out);
  out << "\nThe continuation stages of `ocp::Solve` (`ocp::ContinuationOptions`):\n\n";
  AppendTable(ContinuationFields(), "", &out);
  out << "\nThe integrator of every forward and backward solve (`dae::IntegratorOptions`), under "
         "`solver.integrator`:\n\n";
  AppendTable(IntegratorFields(), "integrator.", &out);
  out << "\nThe transcription (`ocp::TranscriptionOptions`) and the lifted transcription's "
         "options (`ocp::collocation::CollocationOptions`):\n\n";
  AppendTable(TranscriptionFields(), "", &out);
  out << "\n";
  AppendTable(CollocationFields(), "", &out);
  return out.str();
}

std::string SolverOverride(const std::string& key, const std::string& value) {
  const std::string integrator = "integrator.";
  std::vector<std::string> known = FieldKeys(MinimizerFields());
  for (const std::string& k : FieldKeys(ContinuationFields())) known.push_back(k);
  for (const std::string& k : FieldKeys(IntegratorFields())) known.push_back(integrator + k);
  for (const std::string& k : FieldKeys(TranscriptionFields())) known.push_back(k);
  for (const std::string& k : FieldKeys(CollocationFields())) known.push_back(k);
  for (const std::string& k : known) {
    if (k == key) return "solver." + key + "=" + value;
  }
  throw std::invalid_argument("no solver option '" + key + "'" + DidYouMean(key, known));
}

}  // namespace apps
