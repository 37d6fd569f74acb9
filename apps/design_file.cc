#include "apps/design_file.h"

#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <set>

#include <yaml-cpp/yaml.h>

#include "apps/expression.h"
#include "apps/overrides.h"
#include "apps/spec_node.h"
#include "common/input_error.h"
#include "design/analysis.h"

namespace apps {

namespace {

using design::Dual;
using design::Vector;

constexpr double kInf = std::numeric_limits<double>::infinity();

// An expression of the file with the path it came from (for messages), parsed once (Compile)
// against the slots of the names it may use.
struct Text {
  std::string expr;
  std::string where;  // "<file>: <path>"
  std::shared_ptr<const CompiledExpression> code;
};

struct FileModel {
  std::vector<std::string> variables;
  std::vector<std::pair<std::string, Text>> parameters;
  struct Body {
    std::string name;
    Text mass, inertia;
    std::vector<Text> guess;  // 3 or empty
  };
  struct Joint {
    std::string name;
    int body_i = design::kGround, body_j = design::kGround;
    Text xi, yi, xj, yj;
  };
  struct Driver {
    std::string name;
    int body_i = design::kGround, body_j = design::kGround;
    Text offset;
    double rate = 1.0;
  };
  struct Point {
    std::string name;
    int body = design::kGround;
    Text x, y;
  };
  std::vector<Body> bodies;
  std::vector<Joint> joints;
  std::vector<Driver> drivers;
  std::vector<Point> points;
  Text gx{"0", ""}, gy{"0", ""};
  // The names an expression can use, one slot each, in this order: the variables, the parameters,
  // the state quantities of a grid point (StateSlots' order), then I, range, I_ref.
  std::vector<std::string> slots;
  int first_state = 0, first_outer = 0;
};

// The slots of the names visible in a context: [0, design_end) and [from, to).
struct Visible {
  int design_end = 0, from = 0, to = 0;
};

// Parses text once; a later slot shadows an earlier one of the same name (a parameter declared
// with a variable's name, as the name tables did). Throws the file's InputError on an error.
void Compile(const FileModel& m, const Visible& v, Text* text) {
  auto visible = [&m, v](int k) { return k < v.design_end || (k >= v.from && k < v.to); };
  auto slot = [&m, visible](const std::string& name) {
    for (int k = static_cast<int>(m.slots.size()) - 1; k >= 0; --k)
      if (visible(k) && m.slots[k] == name) return k;
    return -1;
  };
  auto names = [&m, visible] {
    std::set<std::string> out;
    for (int k = 0; k < static_cast<int>(m.slots.size()); ++k)
      if (visible(k)) out.insert(m.slots[k]);
    return std::vector<std::string>(out.begin(), out.end());
  };
  try {
    text->code = std::make_shared<const CompiledExpression>(text->expr, slot, names, true);
  } catch (const ExpressionError& e) {
    throw common::InputError(text->where, "'" + text->expr + "': " + e.what() +
                                              " (at character " + std::to_string(e.position()) + ")");
  }
}

template <class T>
T Eval(const Text& text, const std::vector<T>& slots) {
  return text.code->Evaluate(slots.data());
}

// The slots with the variables and parameters at b (the rest zero).
template <class T>
std::vector<T> DesignSlots(const FileModel& m, const Vector<T>& b) {
  std::vector<T> slots(m.slots.size(), T(0.0));
  for (size_t k = 0; k < m.variables.size(); ++k) slots[k] = b[k];
  const size_t nv = m.variables.size();
  for (size_t p = 0; p < m.parameters.size(); ++p) slots[nv + p] = Eval(m.parameters[p].second, slots);
  return slots;
}

template <class T>
design::MechanismData<T> Build(const FileModel& m, const Vector<T>& b) {
  const std::vector<T> n = DesignSlots(m, b);
  design::MechanismData<T> d;
  for (const auto& body : m.bodies) {
    design::BodyData<T> bd{body.name, Eval(body.mass, n), Eval(body.inertia, n)};
    for (int k = 0; k < static_cast<int>(body.guess.size()); ++k)
      bd.guess[k] = design::Value(Eval(body.guess[k], n));
    d.bodies.push_back(bd);
  }
  for (const auto& j : m.joints)
    d.joints.push_back({j.name, j.body_i, design::Vec2<T>(Eval(j.xi, n), Eval(j.yi, n)), j.body_j,
                        design::Vec2<T>(Eval(j.xj, n), Eval(j.yj, n))});
  for (const auto& dr : m.drivers)
    d.drivers.push_back({dr.name, dr.body_i, dr.body_j, Eval(dr.offset, n), dr.rate});
  for (const auto& p : m.points)
    d.points.push_back({p.name, p.body, design::Vec2<T>(Eval(p.x, n), Eval(p.y, n))});
  d.gravity = design::Vec2<T>(Eval(m.gx, n), Eval(m.gy, n));
  return d;
}

const char* const kCoordinate[3] = {"x", "y", "theta"};
const char* const kRate[3] = {"vx", "vy", "omega"};
const char* const kAcceleration[3] = {"ax", "ay", "alpha"};
const char* const kPointQuantity[6] = {"x", "y", "vx", "vy", "ax", "ay"};

// The state slots' names, in StateSlots' order.
std::vector<std::string> StateSlotNames(const FileModel& m) {
  std::vector<std::string> n;
  for (const auto& body : m.bodies)
    for (int c = 0; c < 3; ++c)
      for (const char* q : {kCoordinate[c], kRate[c], kAcceleration[c]}) n.push_back(body.name + "." + q);
  for (const auto& p : m.points)
    for (const char* q : kPointQuantity) n.push_back(p.name + "." + q);
  for (const auto& j : m.joints) n.push_back(j.name + ".fx"), n.push_back(j.name + ".fy");
  for (const auto& d : m.drivers) n.push_back(d.name + ".torque");
  n.push_back("alpha");
  return n;
}

// The slots of one grid point: the design's, and the state quantities: bodies' coordinates,
// rates, accelerations; points' positions, velocities, accelerations; joint forces; driver
// torques; alpha.
template <class T>
std::vector<T> StateSlots(const FileModel& m, const design::PointArgs<T>& x) {
  std::vector<T> n = DesignSlots(m, x.b);
  int slot = m.first_state;
  for (size_t k = 0; k < m.bodies.size(); ++k)
    for (int c = 0; c < 3; ++c) {
      n[slot++] = x.q[3 * k + c];
      n[slot++] = x.v[3 * k + c];
      n[slot++] = x.a[3 * k + c];
    }
  for (const auto& p : x.data.points) {
    const design::PointMotion<T> pm = design::MovePoint<T>(p.body, p.s, x.q, x.v, x.a);
    for (const T& value : {pm.p.x(), pm.p.y(), pm.v.x(), pm.v.y(), pm.a.x(), pm.a.y()}) n[slot++] = value;
  }
  for (int row = 0; row < static_cast<int>(x.lambda.size()); ++row) n[slot++] = x.lambda[row];
  n[slot] = T(x.alpha);
  return n;
}

class DesignReader {
 public:
  DesignReader(const YAML::Node& root, std::string file) : root_(root, file, "", nullptr), file_(file) {}
  design::DesignProblem Read();
  DesignFileExtras Extras() const;

 private:
  Text TextOf(const SpecNode& node) const {
    if (!node.IsScalar()) node.Fail("expected a number or an expression, got " + node.Describe());
    return {node.yaml().as<std::string>(), node.where()};
  }
  int BodyIndex(const SpecNode& node, bool allow_ground) const {
    const std::string name = node.String();
    if (allow_ground && name == "ground") return design::kGround;
    for (size_t k = 0; k < model_->bodies.size(); ++k)
      if (model_->bodies[k].name == name) return static_cast<int>(k);
    node.Fail("unknown body '" + name + "'" + (allow_ground ? " (or ground)" : ""));
  }
  void ReadVariables(const SpecNode& node, design::DesignProblem* p);
  void ReadMechanism(const SpecNode& d);
  void CompileMechanism();
  design::Functional ReadFunctional(const std::string& name, const SpecNode& node,
                                    const design::DesignProblem& p, bool* equality);

  SpecNode root_;
  std::string file_;
  std::shared_ptr<FileModel> model_ = std::make_shared<FileModel>();
  Eigen::VectorXd reference_design_;
};

void DesignReader::ReadVariables(const SpecNode& node, design::DesignProblem* p) {
  std::vector<double> start, lower, upper, scale;
  for (const auto& [name, v] : node.Entries()) {
    if (!IsValidParameterName(name)) v.Fail("not a valid variable name");
    v.ExpectMap({"start", "lower", "upper", "scale"});
    model_->variables.push_back(name);
    p->variable_names.push_back(name);
    start.push_back(v.Get("start").Number());
    lower.push_back(v.Has("lower") ? v.Get("lower").Number(true) : -kInf);
    upper.push_back(v.Has("upper") ? v.Get("upper").Number(true) : kInf);
    scale.push_back(v.Has("scale") ? v.Get("scale").Positive() : 1.0);
  }
  if (start.empty()) node.Fail("declare at least one design variable");
  p->start = Eigen::Map<Eigen::VectorXd>(start.data(), start.size());
  p->lower = Eigen::Map<Eigen::VectorXd>(lower.data(), lower.size());
  p->upper = Eigen::Map<Eigen::VectorXd>(upper.data(), upper.size());
  p->scale = Eigen::Map<Eigen::VectorXd>(scale.data(), scale.size());
}

void DesignReader::ReadMechanism(const SpecNode& d) {
  FileModel& m = *model_;
  if (d.Has("parameters"))
    for (const auto& [name, v] : d.Get("parameters").Entries()) {
      if (!IsValidParameterName(name)) v.Fail("not a valid parameter name");
      m.parameters.push_back({name, TextOf(v)});
    }
  for (const auto& [name, v] : d.Get("bodies").Entries()) {
    v.ExpectMap({"mass", "inertia", "guess"});
    FileModel::Body b{name, TextOf(v.Get("mass")), TextOf(v.Get("inertia")), {}};
    if (v.Has("guess")) {
      const auto items = v.Get("guess").Items();
      if (items.size() != 3) v.Get("guess").Fail("expected [x, y, theta]");
      for (const auto& item : items) b.guess.push_back(TextOf(item));
    }
    m.bodies.push_back(b);
  }
  for (const auto& [name, v] : d.Get("joints").Entries()) {
    v.ExpectMap({"body_i", "point_i", "body_j", "point_j"});
    FileModel::Joint j;
    j.name = name;
    j.body_i = BodyIndex(v.Get("body_i"), true);
    j.body_j = BodyIndex(v.Get("body_j"), true);
    const auto pi = v.Get("point_i").Items(), pj = v.Get("point_j").Items();
    if (pi.size() != 2) v.Get("point_i").Fail("expected [x, y]");
    if (pj.size() != 2) v.Get("point_j").Fail("expected [x, y]");
    j.xi = TextOf(pi[0]);
    j.yi = TextOf(pi[1]);
    j.xj = TextOf(pj[0]);
    j.yj = TextOf(pj[1]);
    m.joints.push_back(j);
  }
  for (const auto& [name, v] : d.Get("drivers").Entries()) {
    v.ExpectMap({"body_i", "body_j", "offset", "rate"});
    FileModel::Driver dr;
    dr.name = name;
    dr.body_i = BodyIndex(v.Get("body_i"), true);
    dr.body_j = v.Has("body_j") ? BodyIndex(v.Get("body_j"), true) : design::kGround;
    dr.offset = v.Has("offset") ? TextOf(v.Get("offset")) : Text{"0", v.where()};
    dr.rate = v.Number("rate", 1.0);
    m.drivers.push_back(dr);
  }
  if (d.Has("points"))
    for (const auto& [name, v] : d.Get("points").Entries()) {
      v.ExpectMap({"body", "at"});
      const auto at = v.Get("at").Items();
      if (at.size() != 2) v.Get("at").Fail("expected [x, y]");
      m.points.push_back({name, BodyIndex(v.Get("body"), true), TextOf(at[0]), TextOf(at[1])});
    }
  if (d.Has("gravity")) {
    const auto g = d.Get("gravity").Items();
    if (g.size() != 2) d.Get("gravity").Fail("expected [gx, gy]");
    m.gx = TextOf(g[0]);
    m.gy = TextOf(g[1]);
  }
}

// The slot layout, then every mechanism expression parsed once: a parameter sees the variables
// and the parameters before it, the bodies, joints, drivers, points and gravity all of them.
void DesignReader::CompileMechanism() {
  FileModel& m = *model_;
  m.slots = m.variables;
  for (const auto& p : m.parameters) m.slots.push_back(p.first);
  m.first_state = static_cast<int>(m.slots.size());
  for (const std::string& n : StateSlotNames(m)) m.slots.push_back(n);
  m.first_outer = static_cast<int>(m.slots.size());
  for (const char* n : {"I", "range", "I_ref"}) m.slots.push_back(n);
  const int nv = static_cast<int>(m.variables.size());
  for (size_t p = 0; p < m.parameters.size(); ++p)
    Compile(m, {nv + static_cast<int>(p)}, &m.parameters[p].second);
  const Visible design{m.first_state};
  for (auto& b : m.bodies) {
    Compile(m, design, &b.mass);
    Compile(m, design, &b.inertia);
    for (Text& g : b.guess) Compile(m, design, &g);
  }
  for (auto& j : m.joints)
    for (Text* t : {&j.xi, &j.yi, &j.xj, &j.yj}) Compile(m, design, t);
  for (auto& dr : m.drivers) Compile(m, design, &dr.offset);
  for (auto& pt : m.points)
    for (Text* t : {&pt.x, &pt.y}) Compile(m, design, t);
  Compile(m, design, &m.gx);
  Compile(m, design, &m.gy);
}

design::Functional DesignReader::ReadFunctional(const std::string& name, const SpecNode& node,
                                                const design::DesignProblem& p, bool* equality) {
  node.ExpectMap({"grid", "integral", "sum", "design", "weights", "value", "equality"});
  *equality = node.Has("equality") && node.Get("equality").Bool();
  int kinds = 0;
  for (const char* k : {"grid", "integral", "sum", "design"}) kinds += node.Has(k) ? 1 : 0;
  if (kinds != 1) node.Fail("give exactly one of grid, integral, sum, design");
  const std::shared_ptr<const FileModel> m = model_;
  if (node.Has("design")) {
    Text t = TextOf(node.Get("design"));
    Compile(*m, {m->first_state}, &t);
    return design::Functional::Design(name, [m, t](const auto& b) { return Eval(t, DesignSlots(*m, b)); });
  }
  Text h = TextOf(node.Get(node.Has("grid") ? "grid" : node.Has("sum") ? "sum" : "integral"));
  Compile(*m, {m->first_outer}, &h);
  auto point = [m, h](const auto& x) { return Eval(h, StateSlots(*m, x)); };
  if (node.Has("grid")) {
    if (node.Has("value") || node.Has("weights")) node.Fail("a grid functional takes no value or weights");
    return design::Functional::GridPoint(name, point);
  }
  const double range = p.grid.range();
  // I at the reference design (when the file gives one): I_ref in the value expression.
  double reference = std::numeric_limits<double>::quiet_NaN();
  if (reference_design_.size() > 0) {
    const design::Functional probe = design::Functional::GridPoint(name, point);
    try {
      const design::DesignEvaluation e(p.mechanism, p.grid, reference_design_, p.analysis);
      reference = p.grid.weights.dot(e.PointValues(probe));
    } catch (const design::AssemblyError& error) {
      root_.Get("design").Get("reference_design").Fail(error.what());
    }
  }
  Text g = node.Has("value") ? TextOf(node.Get("value")) : Text{"I", node.where()};
  const int outer_names = std::isnan(reference) ? 2 : 3;  // I, range (, I_ref)
  Compile(*m, {m->first_state, m->first_outer, m->first_outer + outer_names}, &g);
  auto outer = [m, g, range, reference](const auto& i, const auto& b) {
    using T = std::decay_t<decltype(i)>;
    std::vector<T> n = DesignSlots(*m, b);
    n[m->first_outer] = i;
    n[m->first_outer + 1] = T(range);
    n[m->first_outer + 2] = T(std::isnan(reference) ? 0.0 : reference);
    return Eval(g, n);
  };
  if (node.Has("integral")) {
    if (node.Has("weights")) node.Fail("an integral takes the grid's quadrature weights");
    return design::Functional::Integral(name, point, outer);
  }
  const SpecNode w = node.Get("weights");
  w.ExpectMap({"first", "last"});
  Eigen::VectorXd weights = Eigen::VectorXd::Zero(p.grid.alphas.size());
  weights[0] += w.Number("first", 0.0);
  weights[weights.size() - 1] += w.Number("last", 0.0);
  return design::Functional::WeightedSum(name, weights, point, outer);
}

design::DesignProblem DesignReader::Read() {
  root_.ExpectMap({"design"});
  const SpecNode d = root_.Get("design");
  d.ExpectMap({"name", "description", "variables", "parameters", "bodies", "joints", "drivers",
               "points", "gravity", "input", "reference_design", "cost", "constraints",
               "plot"});
  design::DesignProblem p;
  p.id = d.String("name", "design");
  ReadVariables(d.Get("variables"), &p);
  ReadMechanism(d);
  CompileMechanism();
  const std::shared_ptr<const FileModel> m = model_;
  p.mechanism = design::MechanismDefinition(
      static_cast<int>(m->variables.size()), [m](const auto& b) { return Build(*m, b); });
  const SpecNode in = d.Get("input");
  in.ExpectMap({"from", "to", "points", "periodic", "rate"});
  const bool periodic = in.Has("periodic") && in.Get("periodic").Bool();
  p.grid = design::InputGrid::Uniform(in.Get("from").Number(), in.Get("to").Number(),
                                      in.Get("points").Integer(2), periodic);
  p.grid.rates.alpha_rate = in.Number("rate", 1.0);
  // The mechanism data at the start: expression errors and inconsistent data surface here.
  try {
    design::CheckMechanism(p.mechanism.Build(p.start));
  } catch (const common::InputError& e) {
    if (e.where().rfind(file_, 0) == 0) throw;
    throw common::InputError(file_ + ": design", e.what());
  }
  if (d.Has("reference_design")) {
    const SpecNode r = d.Get("reference_design");
    r.ExpectMap(m->variables);
    reference_design_ = p.start;
    for (size_t k = 0; k < m->variables.size(); ++k)
      if (r.Has(m->variables[k])) reference_design_[k] = r.Get(m->variables[k]).Number();
  }
  bool equality = false;
  p.cost = ReadFunctional("cost", d.Get("cost"), p, &equality);
  if (equality) d.Get("cost").Fail("a cost is not an equality");
  if (d.Has("constraints"))
    for (const auto& [name, v] : d.Get("constraints").Entries()) {
      design::DesignConstraint c{ReadFunctional(name, v, p, &equality), false};
      c.equality = equality;
      p.constraints.push_back(c);
    }
  const std::string name = p.id;
  p.id = file_;  // Check's messages then read "<file>: design.<variable>: ..."
  try {
    p.Check();
    p.id = name;
  } catch (const design::AssemblyError& e) {
    throw common::InputError(file_ + ": design", std::string("the start design: ") + e.what());
  } catch (const common::InputError& e) {
    if (e.where().rfind(file_, 0) == 0) throw;
    throw common::InputError(file_ + ": " + e.where(), e.problem());
  }
  return p;
}

DesignFileExtras DesignReader::Extras() const {
  DesignFileExtras extras;
  extras.reference_design = reference_design_;
  const SpecNode d = root_.Get("design");
  if (!d.Has("plot")) return extras;
  const SpecNode plot = d.Get("plot");
  plot.ExpectMap({"wanted_path", "units"});
  if (plot.Has("wanted_path"))
    for (const SpecNode& item : plot.Get("wanted_path").Items()) {
      const auto xy = item.Items();
      if (xy.size() != 2) item.Fail("expected [x, y]");
      extras.wanted_path.emplace_back(xy[0].Number(), xy[1].Number());
    }
  if (plot.Has("units")) {
    const std::string units = plot.Get("units").String();
    if (units != "si" && units != "none") plot.Get("units").Fail("expected si or none");
    extras.si_units = units == "si";
  }
  return extras;
}

YAML::Node LoadYaml(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw common::InputError(file, "cannot open the file");
  try {
    return YAML::Load(in);
  } catch (const YAML::ParserException& e) {
    throw common::InputError(file + ": line " + std::to_string(e.mark.line + 1),
                             "YAML syntax error: " + e.msg);
  }
}

}  // namespace

bool IsDesignFile(const std::string& file) {
  const YAML::Node root = LoadYaml(file);
  return root.IsMap() && root["design"];
}

design::DesignProblem ReadDesignFile(const std::string& file,
                                     const std::vector<std::string>& overrides,
                                     DesignFileExtras* extras) {
  YAML::Node root = LoadYaml(file);
  for (const std::string& o : overrides) ApplyOverride(root, o, file);
  DesignReader reader(root, file);
  design::DesignProblem p = reader.Read();
  if (extras) *extras = reader.Extras();
  return p;
}

}  // namespace apps
