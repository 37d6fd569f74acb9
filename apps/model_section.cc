// The model section of a problem file: bodies, joints, forces, inputs and initial_state.
#include <string>
#include <vector>

#include "apps/section_readers.h"
#include "apps/suggest.h"

namespace apps {
namespace {

constexpr const char* kGroundName = "ground";

// A body's name at `node`, checked against the bodies read so far (and the ground when allowed).
std::string BodyName(const ProblemSpec& spec, const SpecNode& node, bool allow_ground) {
  const std::string name = node.String();
  if (name == kGroundName) {
    if (allow_ground) return name;
    node.Fail("must be a body, not the ground");
  }
  std::vector<std::string> known = spec.BodyNames();
  if (allow_ground) known.push_back(kGroundName);
  CheckKnown(node, name, known, "body");
  return name;
}

void ReadBodies(const SpecNode& node, ProblemSpec* spec) {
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
    spec->bodies.push_back(body);
  }
}

void ReadJoints(const SpecNode& node, ProblemSpec* spec) {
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
      joint.body = BodyName(*spec, j.Get("body"), true);
      if (j.Has("other")) joint.other = BodyName(*spec, j.Get("other"), true);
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
      const std::vector<std::string> coordinates = spec->CoordinateNames();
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
    spec->joints.push_back(joint);
  }
}

void ReadForces(const SpecNode& node, ProblemSpec* spec) {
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
    force.body = BodyName(*spec, f.Get("body"), true);
    if (f.Has("other")) force.other = BodyName(*spec, f.Get("other"), true);
    if (force.other == force.body) {
      (f.Has("other") ? f.Get("other") : f).Fail(
          force.body == kGroundName ? "a force element needs at least one body besides the ground"
                                    : "a force element needs two different bodies");
    }
    if (f.Has("point")) force.point = f.Get("point").Vector2();
    if (f.Has("other_point")) force.other_point = f.Get("other_point").Vector2();
    spec->forces.push_back(force);
  }
}

void ReadInputs(const SpecNode& node, ProblemSpec* spec) {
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
    input.body = BodyName(*spec, in.Get("body"), false);
    if (in.Has("reaction_body")) {
      input.reaction_body = BodyName(*spec, in.Get("reaction_body"), false);
      if (input.reaction_body == input.body) {
        in.Get("reaction_body").Fail("must differ from 'body'");
      }
    }
    spec->inputs.push_back(input);
  }
}

void ReadInitialState(const SpecNode& node, ProblemSpec* spec) {
  node.ExpectMap({"hold", "max_correction"});
  if (node.Has("hold")) {
    const SpecNode hold = node.Get("hold");
    std::vector<std::string> known = spec->CoordinateNames();
    for (const std::string& v : spec->VelocityNames()) known.push_back(v);
    spec->initial_state.hold = hold.Names();
    const std::vector<SpecNode> items =
        hold.IsSequence() ? hold.Items() : std::vector<SpecNode>{hold};
    for (const SpecNode& item : items) CheckKnown(item, item.String(), known, "coordinate or velocity");
  }
  if (node.Has("max_correction")) {
    spec->initial_state.max_correction = node.Get("max_correction").Positive();
  }
}

}  // namespace

void ReadModelSection(const ProblemFileTop& top, ProblemSpec* spec) {
  ReadBodies(top.At("bodies"), spec);
  if (top.Has("joints")) ReadJoints(top.At("joints"), spec);
  if (top.Has("forces")) ReadForces(top.At("forces"), spec);
  ReadInputs(top.At("inputs"), spec);
  if (top.Has("initial_state")) ReadInitialState(top.At("initial_state"), spec);
}

}  // namespace apps
