#include "apps/reference_builder.h"

#include <cmath>

#include <fmt/format.h>

#include "apps/model_builder.h"
#include "apps/spec_node.h"
#include "apps/suggest.h"
#include "common/input_error.h"
#include "problems/minimal/minimal_model.h"

namespace apps {
namespace {

// Relative agreement demanded between the file's data and the reference family's assumptions
// (inertia of a uniform rod, targets on q(theta_target)): expressions in the file reproduce
// them to rounding.
constexpr double kShapeTolerance = 1e-9;

class Mapper {
 public:
  explicit Mapper(const LoadedProblem& p) : s_(p.spec) {}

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

  problems::ReferenceProblem Build() const {
    Expect(s_.gravity.x() == 0.0, "gravity", "must point along -y");
    const std::string& family = s_.reference_model;
    problems::ReferenceProblem r;
    const std::vector<std::string> all_joints = s_.JointNames();
    if (family == "sliding_masses") {
      ExpectBodies(2);
      Expect(s_.forces.size() == 2 && s_.forces[0].type == ForceType::kSpring &&
                 s_.forces[1].type == ForceType::kSpring && s_.forces[0].rest_length == 0 &&
                 s_.forces[1].rest_length == 0,
             "forces", "needs two zero-length springs");
      Expect(s_.joints.size() == 3 && s_.joints[2].type == JointType::kLinear, "joints",
             "needs two guides and a linear tie, in that order");
      r = problems::ReferenceProblem::Catalogue("SM-1a");
      r.sm.m1 = s_.bodies[0].mass;
      r.sm.m2 = s_.bodies[1].mass;
      r.sm.k1 = s_.forces[0].stiffness;
      r.sm.k2 = s_.forces[1].stiffness;
      r.x0 = Eigen::Vector2d(s_.bodies[0].position.x(), s_.bodies[0].velocity.x());
      ReadCost(&r, {s_.joints[2].name}, {});
    } else if (family == "pendulum") {
      ExpectBodies(1);
      const std::string rod = s_.bodies[0].name;
      const JointSpec& pin = Joint(0, rod, "ground");
      r = problems::ReferenceProblem::Catalogue("PD-2a");
      r.pd.mass = s_.bodies[0].mass;
      r.pd.half_length = HalfLength(pin, pin.point, "point", -1.0);
      ExpectRod(s_.bodies[0], r.pd.half_length);
      r.x0 = Eigen::Vector2d(s_.bodies[0].angle, s_.bodies[0].angular_velocity);
      const std::vector<std::string> q = s_.CoordinateNames();
      ReadCost(&r, all_joints, q);
      ReadTargets(&r, {rod + ".theta"});
    } else if (family == "manipulator") {
      ExpectBodies(2);
      const std::string l1 = s_.bodies[0].name, l2 = s_.bodies[1].name;
      const JointSpec& shoulder = Joint(0, l1, "ground");
      const JointSpec& elbow = Joint(1, l1, l2);
      r = problems::ReferenceProblem::Catalogue("MP-3a");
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
      ReadCost(&r, all_joints, s_.CoordinateNames());
      ReadTargets(&r, {l1 + ".theta", l2 + ".theta"});
    } else if (family == "chain") {
      const int n = static_cast<int>(s_.bodies.size());
      r = problems::ReferenceProblem::Catalogue("CH-" + std::to_string(std::min(n, 8)));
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
      ReadCost(&r, all_joints, angles);
      ReadTargets(&r, angles);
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

}  // namespace

problems::ReferenceProblem BuildReferenceProblem(const LoadedProblem& p) {
  if (p.spec.reference_model.empty()) {
    throw common::InputError(p.spec.file, "names no minimal-coordinate model (reference.model)");
  }
  return Mapper(p).Build();
}

}  // namespace apps
