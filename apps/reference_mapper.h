// The file -> minimal-coordinate family mapping shared by the two references of `dmoc
// reference` (reference_builder.h): every check that the file has exactly the family's shape
// (bodies, joints, rod inertias, inputs, cost terms, targets), each failure a common::InputError
// naming the file and the first entry that differs. Build() returns the family's data as a
// problems::ReferenceProblem (model, x0, tf, gravity, cost weights, theta_target).
#pragma once

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "apps/model_builder.h"
#include "apps/problem_spec.h"
#include "apps/spec_node.h"
#include "apps/suggest.h"
#include "common/input_error.h"
#include "problems/minimal/minimal_model.h"
#include "problems/reference/reference_problem.h"

namespace apps {

// Relative agreement demanded between the file's data and the reference family's assumptions
// (inertia of a uniform rod, targets on q(theta_target)): expressions in the file reproduce
// them to rounding.
inline constexpr double kShapeTolerance = 1e-9;

class ReferenceMapper {
 public:
  explicit ReferenceMapper(const ProblemSpec& s) : s_(s) {}

  [[noreturn]] void Fail(const std::string& path, const std::string& what) const {
    throw common::InputError(s_.file + ": " + path,
                          what + " (reference model '" + s_.reference_model + "')");
  }
  void Expect(bool ok, const std::string& path, const std::string& what) const {
    if (!ok) Fail(path, what);
  }
  bool Close(double a, double b) const {
    return std::fabs(a - b) <= kShapeTolerance * std::max(1.0, std::fabs(b));
  }

  void ExpectBodies(size_t n) const {
    Expect(s_.bodies.size() == n, "bodies",
           fmt::format("needs {} bodies, the file has {}", n, s_.bodies.size()));
  }
  void ExpectRod(const BodySpec& b, double half_length) const {
    Expect(Close(b.inertia, b.mass * half_length * half_length / 3.0), b.path + ".inertia",
           fmt::format("must be that of a uniform rod, m l^2 / 3 = {}, got {}",
                       FormatNumber(b.mass * half_length * half_length / 3.0),
                       FormatNumber(b.inertia)));
  }
  // Half-length of a link from a joint point (l, 0) or (-l, 0) on its body axis.
  double HalfLength(const JointSpec& j, const Eigen::Vector2d& point, const std::string& key,
                    double sign) const {
    Expect(point.y() == 0.0 && sign * point.x() > 0.0, j.path + "." + key,
           fmt::format("must be ({}l, 0) on the link's axis", sign > 0 ? "" : "-"));
    return std::fabs(point.x());
  }
  const JointSpec& Joint(size_t k, const std::string& body, const std::string& other) const {
    Expect(k < s_.joints.size(), "joints", "has too few joints");
    const JointSpec& j = s_.joints[k];
    Expect(j.type == JointType::kRevolute && j.body == body && j.other == other, j.path,
           "must be a revolute joint between '" + body + "' and '" + other + "'");
    if (other == "ground") {
      Expect(j.other_point.isZero(), j.path + ".other_point", "must be the ground origin");
    }
    return j;
  }

  // Weights of the cost, one per kind; each term's weights must be equal.
  double UniformWeight(const CostTermSpec& t) const {
    for (double w : t.weights) {
      Expect(w == t.weights[0], t.path + ".weight", "must be the same for every entry");
    }
    return t.weights.empty() ? 0.0 : t.weights[0];
  }

  void ReadCost(problems::ReferenceProblem* r, const std::vector<std::string>& reaction_joints,
                const std::vector<std::string>& terminal_coordinates) const {
    r->control_weight = 0.0;
    r->lambda_weight = 0.0;
    r->alpha = r->beta = 0.0;
    bool control = false, reaction = false;
    for (const CostTermSpec& t : s_.running_cost) {
      if (t.kind == CostKind::kControl) {
        Expect(!control && t.names == s_.InputNames(), t.path,
               "one control term over every input is all the reference has");
        r->control_weight = UniformWeight(t);
        control = true;
      } else if (t.kind == CostKind::kReaction) {
        Expect(!reaction && t.names == reaction_joints && t.components.empty(), t.path,
               "the reference's reaction term counts every multiplier of " +
                   QuotedList(reaction_joints));
        r->lambda_weight = UniformWeight(t);
        reaction = true;
      } else {
        Fail(t.path, "the reference has no tracking terms");
      }
    }
    Expect(control, "cost.running", "needs a control term");
    for (const CostTermSpec& t : s_.terminal_cost) {
      const std::vector<std::string> expected =
          t.kind == CostKind::kPosition ? terminal_coordinates : Velocities(terminal_coordinates);
      Expect(t.names == expected, t.path,
             "the reference's terminal term covers " + QuotedList(expected));
      if (t.kind == CostKind::kPosition) {
        r->alpha = UniformWeight(t);
      } else {
        r->beta = UniformWeight(t);
        for (double x : t.targets) Expect(x == 0.0, t.path + ".target", "must be 0 (at rest)");
      }
    }
  }

  // Angle targets from the terminal position term; the other targets must be q(theta_target).
  void ReadTargets(problems::ReferenceProblem* r, const std::vector<std::string>& angles) const {
    r->theta_target = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(angles.size()));
    const CostTermSpec* position = nullptr;
    for (const CostTermSpec& t : s_.terminal_cost) {
      if (t.kind == CostKind::kPosition) position = &t;
    }
    if (!position) return;
    for (size_t i = 0; i < angles.size(); ++i) {
      r->theta_target[i] = position->targets[IndexOf(position->names, angles[i])];
    }
    const auto model = r->MakeModel();
    Eigen::VectorXd x = Eigen::VectorXd::Zero(model->nx());
    x.head(r->theta_target.size()) = r->theta_target;
    const Eigen::VectorXd q = model->DescriptorPositions(x);
    const std::vector<std::string> names = s_.CoordinateNames();
    for (size_t i = 0; i < position->names.size(); ++i) {
      const double want = q[IndexOf(names, position->names[i])];
      Expect(Close(position->targets[i], want), position->path + ".target",
             fmt::format("{} must be {} (the position of the target angles), got {}",
                         position->names[i], FormatNumber(want),
                         FormatNumber(position->targets[i])));
    }
  }

  std::vector<std::string> Velocities(const std::vector<std::string>& coordinates) const {
    const std::vector<std::string> q = s_.CoordinateNames(), v = s_.VelocityNames();
    std::vector<std::string> out;
    for (const std::string& c : coordinates) out.push_back(v[IndexOf(q, c)]);
    return out;
  }

  // The file's force elements, inputs and joints beyond what the family has are elements the
  // reference would silently leave out: each is refused by name.
  void ExpectNoForces() const {
    if (!s_.forces.empty()) {
      Fail(s_.forces[0].path, "the reference model has no force elements (springs, dampers, "
                              "torsional elements); it cannot represent this one");
    }
  }
  void ExpectJoints(size_t n) const {
    if (s_.joints.size() > n) {
      Fail(s_.joints[n].path, fmt::format("the reference model has {} joints; it cannot "
                                          "represent this one", n));
    }
    Expect(s_.joints.size() == n, "joints",
           fmt::format("needs {} joints, the file has {}", n, s_.joints.size()));
  }
  // One input per entry of `bodies`, in order, each of `kind` on that body with no reaction body
  // (the reference's torques are absolute: u_i acts on link i and on nothing else).
  void ExpectInputs(dae::InputKind kind, const std::vector<std::string>& bodies) const {
    const char* const kind_name = kind == dae::InputKind::kTorque ? "torque" : "force_x";
    if (s_.inputs.size() > bodies.size()) {
      Fail(s_.inputs[bodies.size()].path,
           fmt::format("the reference model has {} input{}; it cannot represent this one",
                       bodies.size(), bodies.size() == 1 ? "" : "s"));
    }
    Expect(s_.inputs.size() == bodies.size(), "inputs",
           fmt::format("needs {} inputs, the file has {}", bodies.size(), s_.inputs.size()));
    for (size_t i = 0; i < bodies.size(); ++i) {
      const InputSpec& in = s_.inputs[i];
      Expect(in.kind == kind, in.path + ".type",
             fmt::format("must be '{}' (the reference model's input {} is a {} on '{}')",
                         kind_name, i + 1, kind_name, bodies[i]));
      Expect(in.body == bodies[i], in.path + ".body",
             "must be '" + bodies[i] + "' (the reference model's input " +
                 std::to_string(i + 1) + " acts on it)");
      Expect(in.reaction_body.empty(), in.path + ".reaction_body",
             "the reference model's inputs act on one body each (absolute, no reaction body); "
             "it cannot represent '" + in.reaction_body + "'");
    }
  }

  void ExpectGuide(size_t k, const std::string& mass) const {
    const JointSpec& j = s_.joints[k];
    Expect(j.type == JointType::kTranslational && j.body == "ground" && j.other == mass &&
               j.point.isZero() && j.other_point.isZero() && j.axis.y() == 0.0 &&
               j.axis.x() != 0.0,
           j.path, "must be a translational guide of '" + mass +
                       "' along the ground's x axis through the origin");
  }
  void ExpectTie() const {
    const JointSpec& j = s_.joints[2];
    const std::string x1 = s_.bodies[0].name + ".x", x2 = s_.bodies[1].name + ".x";
    Expect(j.type == JointType::kLinear && j.terms.size() == 2 && j.constant == 0.0 &&
               j.terms[0].coefficient != 0.0 &&
               ((j.terms[0].coordinate == x1 && j.terms[1].coordinate == x2) ||
                (j.terms[0].coordinate == x2 && j.terms[1].coordinate == x1)) &&
               j.terms[1].coefficient == -j.terms[0].coefficient,
           j.path, "must be the linear tie " + x1 + " - " + x2 + " = 0");
  }
  void ExpectGroundSpring(size_t k, const std::string& mass) const {
    Expect(k < s_.forces.size(), "forces", "needs two zero-length springs");
    const ForceSpec& f = s_.forces[k];
    Expect(f.type == ForceType::kSpring, f.path + ".type", "must be a spring");
    Expect(f.body == mass && f.other == "ground" && f.point.isZero() && f.other_point.isZero(),
           f.path, "must join the centre of '" + mass + "' to the ground origin");
    Expect(f.rest_length == 0.0, f.path + ".rest_length", "must be 0");
  }

  problems::ReferenceProblem SlidingMasses() const {
    ExpectBodies(2);
    ExpectJoints(3);
    ExpectGuide(0, s_.bodies[0].name);
    ExpectGuide(1, s_.bodies[1].name);
    ExpectTie();
    ExpectGroundSpring(0, s_.bodies[0].name);
    ExpectGroundSpring(1, s_.bodies[1].name);
    if (s_.forces.size() > 2) {
      Fail(s_.forces[2].path, "the reference model has two springs; it cannot represent this "
                              "force element");
    }
    ExpectInputs(dae::InputKind::kForceX, {s_.bodies[0].name});
    problems::ReferenceProblem r = problems::ReferenceProblem::Catalogue("SM-1a");
    r.sm.m1 = s_.bodies[0].mass;
    r.sm.m2 = s_.bodies[1].mass;
    r.sm.k1 = s_.forces[0].stiffness;
    r.sm.k2 = s_.forces[1].stiffness;
    r.x0 = Eigen::Vector2d(s_.bodies[0].position.x(), s_.bodies[0].velocity.x());
    ReadCost(&r, {s_.joints[2].name}, {});
    return r;
  }

  problems::ReferenceProblem Pendulum() const {
    ExpectBodies(1);
    ExpectJoints(1);
    ExpectNoForces();
    const std::string rod = s_.bodies[0].name;
    ExpectInputs(dae::InputKind::kTorque, {rod});
    const JointSpec& pin = Joint(0, rod, "ground");
    problems::ReferenceProblem r = problems::ReferenceProblem::Catalogue("PD-2a");
    r.pd.mass = s_.bodies[0].mass;
    r.pd.half_length = HalfLength(pin, pin.point, "point", -1.0);
    ExpectRod(s_.bodies[0], r.pd.half_length);
    r.x0 = Eigen::Vector2d(s_.bodies[0].angle, s_.bodies[0].angular_velocity);
    ReadCost(&r, s_.JointNames(), s_.CoordinateNames());
    ReadTargets(&r, {rod + ".theta"});
    return r;
  }

  problems::ReferenceProblem Manipulator() const {
    ExpectBodies(2);
    ExpectJoints(2);
    ExpectNoForces();
    const std::string l1 = s_.bodies[0].name, l2 = s_.bodies[1].name;
    ExpectInputs(dae::InputKind::kTorque, {l1, l2});
    const JointSpec& shoulder = Joint(0, l1, "ground");
    const JointSpec& elbow = Joint(1, l1, l2);
    problems::ReferenceProblem r = problems::ReferenceProblem::Catalogue("MP-3a");
    r.mp.m1 = s_.bodies[0].mass;
    r.mp.m2 = s_.bodies[1].mass;
    r.mp.l1 = HalfLength(shoulder, shoulder.point, "point", -1.0);
    Expect(Close(HalfLength(elbow, elbow.point, "point", 1.0), r.mp.l1), elbow.path + ".point",
           "must be (l1, 0) with the shoulder's l1");
    r.mp.l2 = HalfLength(elbow, elbow.other_point, "other_point", -1.0);
    ExpectRod(s_.bodies[0], r.mp.l1);
    ExpectRod(s_.bodies[1], r.mp.l2);
    r.x0 = Eigen::Vector4d(s_.bodies[0].angle, s_.bodies[1].angle,
                           s_.bodies[0].angular_velocity, s_.bodies[1].angular_velocity);
    ReadCost(&r, s_.JointNames(), s_.CoordinateNames());
    ReadTargets(&r, {l1 + ".theta", l2 + ".theta"});
    return r;
  }

  problems::ReferenceProblem Chain() const {
    const int n = static_cast<int>(s_.bodies.size());
    Expect(n >= 1, "bodies", "needs at least one link");
    ExpectJoints(static_cast<size_t>(n));
    ExpectNoForces();
    ExpectInputs(dae::InputKind::kTorque, s_.BodyNames());
    problems::ReferenceProblem r =
        problems::ReferenceProblem::Catalogue("CH-" + std::to_string(std::min(n, 8)));
    r.ch.links = n;
    r.ch.mass = s_.bodies[0].mass;
    const JointSpec& first = Joint(0, s_.bodies[0].name, "ground");
    r.ch.half_length = HalfLength(first, first.point, "point", -1.0);
    r.x0 = Eigen::VectorXd::Zero(2 * n);
    std::vector<std::string> angles;
    for (int k = 0; k < n; ++k) {
      const BodySpec& b = s_.bodies[k];
      Expect(Close(b.mass, r.ch.mass), b.path + ".mass", "every link must have the same mass");
      ExpectRod(b, r.ch.half_length);
      if (k > 0) {
        const JointSpec& j = Joint(k, s_.bodies[k - 1].name, b.name);
        Expect(Close(HalfLength(j, j.point, "point", 1.0), r.ch.half_length) &&
                   Close(HalfLength(j, j.other_point, "other_point", -1.0), r.ch.half_length),
               j.path, "every link must have the same half-length");
      }
      r.x0[k] = b.angle;
      r.x0[n + k] = b.angular_velocity;
      angles.push_back(b.name + ".theta");
    }
    ReadCost(&r, s_.JointNames(), angles);
    ReadTargets(&r, angles);
    return r;
  }

  problems::ReferenceProblem Build() const {
    Expect(s_.gravity.x() == 0.0, "gravity", "must point along -y");
    const std::string& family = s_.reference_model;
    problems::ReferenceProblem r;
    if (family == "sliding_masses") {
      r = SlidingMasses();
    } else if (family == "pendulum") {
      r = Pendulum();
    } else if (family == "manipulator") {
      r = Manipulator();
    } else if (family == "chain") {
      r = Chain();
    } else {
      Fail("reference.model", "unknown model; known: 'sliding_masses', 'pendulum', "
                              "'manipulator', 'chain'");
    }
    r.id = s_.name;
    r.gravity = -s_.gravity.y();
    r.tf = s_.tf - s_.t0;
    Expect(s_.t0 == 0.0, "horizon.t0", "must be 0");
    return r;
  }

 private:
  const ProblemSpec& s_;
};

}  // namespace apps
