#include "apps/model_builder.h"

#include <memory>

#include "dae/linear_constraint.h"
#include "dae/linear_damper.h"
#include "dae/linear_spring.h"
#include "dae/revolute_joint.h"
#include "dae/torsional_spring_damper.h"
#include "dae/translational_joint.h"

namespace apps {

int IndexOf(const std::vector<std::string>& names, const std::string& name) {
  for (size_t i = 0; i < names.size(); ++i) {
    if (names[i] == name) return static_cast<int>(i);
  }
  return -1;
}

dae::DescriptorModel BuildModel(const ProblemSpec& spec) {
  return WithFile(spec.file, [&]() {
    dae::DescriptorModel model;
    model.SetGravity(spec.gravity);
    const std::vector<std::string> bodies = spec.BodyNames();
    auto body_index = [&](const std::string& name) {
      return name == "ground" ? dae::kGround : IndexOf(bodies, name);
    };
    auto angle = [&](const std::string& name) {
      const int b = body_index(name);
      return b == dae::kGround ? 0.0 : spec.bodies[b].angle;
    };
    for (const BodySpec& b : spec.bodies) {
      dae::Body body;
      body.name = b.name;
      body.mass = b.mass;
      body.inertia = b.inertia;
      body.q0 << b.position, b.angle;
      body.v0 << b.velocity, b.angular_velocity;
      model.AddBody(body);
    }
    for (const JointSpec& j : spec.joints) {
      switch (j.type) {
        case JointType::kRevolute:
          model.AddConstraint(std::make_unique<dae::RevoluteJoint>(
              j.name, body_index(j.body), j.point, body_index(j.other), j.other_point));
          break;
        case JointType::kTranslational:
          // The relative angle the joint keeps is the one the file starts with.
          model.AddConstraint(std::make_unique<dae::TranslationalJoint>(
              j.name, body_index(j.body), j.point, j.axis, body_index(j.other), j.other_point,
              angle(j.body) - angle(j.other)));
          break;
        case JointType::kLinear: {
          std::vector<dae::LinearTerm> terms;
          for (const LinearTerm& t : j.terms) {
            const size_t dot = t.coordinate.rfind('.');
            const std::string suffix = t.coordinate.substr(dot + 1);
            int k = 0;
            while (k < 3 && suffix != kCoordinateSuffixes[k]) ++k;
            terms.push_back({body_index(t.coordinate.substr(0, dot)), k, t.coefficient});
          }
          model.AddConstraint(
              std::make_unique<dae::LinearConstraint>(j.name, std::move(terms), j.constant));
          break;
        }
      }
    }
    for (const ForceSpec& f : spec.forces) {
      const int bi = body_index(f.body), bj = body_index(f.other);
      switch (f.type) {
        case ForceType::kSpring:
          model.AddForceElement(std::make_unique<dae::LinearSpring>(
              f.name, bi, f.point, bj, f.other_point, f.stiffness, f.rest_length));
          break;
        case ForceType::kDamper:
          model.AddForceElement(std::make_unique<dae::LinearDamper>(f.name, bi, f.point, bj,
                                                                    f.other_point, f.damping));
          break;
        case ForceType::kTorsional:
          model.AddForceElement(std::make_unique<dae::TorsionalSpringDamper>(
              f.name, bi, bj, f.stiffness, f.rest_angle, f.damping));
          break;
      }
    }
    for (const InputSpec& in : spec.inputs) {
      dae::Input input;
      input.name = in.name;
      input.kind = in.kind;
      input.body = body_index(in.body);
      input.reaction_body = in.reaction_body.empty() ? dae::kGround : body_index(in.reaction_body);
      model.AddInput(input);
    }
    model.Finalize();
    return model;
  });
}

void HeldIndices(const ProblemSpec& spec, std::vector<int>* held_q, std::vector<int>* held_v) {
  const std::vector<std::string> coordinates = spec.CoordinateNames();
  const std::vector<std::string> velocities = spec.VelocityNames();
  held_q->clear();
  held_v->clear();
  for (const std::string& name : spec.initial_state.hold) {
    const int iq = IndexOf(coordinates, name);
    if (iq >= 0) {
      held_q->push_back(iq);
    } else {
      held_v->push_back(IndexOf(velocities, name));
    }
  }
}

}  // namespace apps
