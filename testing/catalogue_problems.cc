#include "testing/catalogue_problems.h"

#include <cmath>
#include <memory>

#include "testing/catalogue_models.h"
#include "common/input_error.h"

namespace ocp {

namespace {

constexpr double kPi = 3.14159265358979323846;

std::shared_ptr<const dae::DescriptorModel> Share(dae::DescriptorModel&& m) {
  return std::make_shared<const dae::DescriptorModel>(std::move(m));
}

Problem Base(const std::string& id, const std::string& description, ControlKind kind, int n) {
  Problem p;
  p.name = id;
  p.description = description;
  p.t0 = 0.0;
  p.tf = 1.0;
  p.control.kind = kind;
  p.control.intervals = n;
  return p;
}

Problem SlidingMasses(const std::string& id, ControlKind kind, int n) {
  const bool c = id == "SM-1c";
  Problem p = Base(id,
                   "Two sliding masses on springs tied to equal displacement (Suh 5.1); "
                   "r = u^2" + std::string(id == "SM-1a" ? "" : " + lambda_tie^2"),
                   kind, n);
  if (c)
    p.model = Share(dae::MakeSlidingMasses(0.5, 1.0, 0.5, 10.0, 1.0, 0.0));
  else
    p.model = Share(dae::MakeSlidingMasses(10.0, 20.0, 5.0, 10.0, 1.0, 2.0));
  p.control.initial_value = Eigen::VectorXd::Constant(1, 10.0);  // Suh's initial guess
  p.running_cost.push_back(ControlSquares(*p.model, 1.0));
  if (id != "SM-1a") p.running_cost.push_back(ReactionSquares(*p.model, "tie", 1.0));
  return p;
}

Problem Pendulum(const std::string& id, ControlKind kind, int n) {
  const double m = 10.0, l = 1.0;
  Problem p = Base(id, "Uniform rod pinned to the ground, torque u (Suh 5.2)", kind, n);
  p.model = Share(dae::MakePendulum(m, l, -0.5236, 1.0));
  p.held_q = {2};  // theta(0) and theta'(0) given; x, y and rates from the constraint
  p.held_v = {2};
  p.running_cost.push_back(ControlSquares(*p.model, 1.0));
  if (id == "PD-2b") {
    p.running_cost.push_back(ReactionSquares(*p.model, "pin", 1.0));
    const double th = -1.57;
    Eigen::VectorXd qd(3);
    qd << l * std::cos(th), l * std::sin(th), th;
    p.terminal_cost.push_back(
        TerminalCoordinates(*p.model, {}, Eigen::VectorXd::Constant(3, 100.0), qd));
    p.terminal_cost.push_back(TerminalVelocities(*p.model, {}, Eigen::VectorXd::Constant(3, 100.0),
                                                 Eigen::VectorXd::Zero(3)));
  }
  return p;
}

Problem Manipulator(const std::string& id, ControlKind kind, int n) {
  const double l1 = 0.5, l2 = 0.5;
  Problem p = Base(id, "Two-link manipulator hanging from a ground pin, absolute torques (Suh 5.3)",
                   kind, n);
  p.model = Share(dae::MakeTwoLinkArm(1.0, l1, 1.0, l2, -kPi / 3.0, -kPi / 6.0));
  p.held_q = {2, 5};
  p.held_v = {2, 5};
  p.running_cost.push_back(ControlSquares(*p.model, 1.0));
  if (id == "MP-3b") {
    p.running_cost.push_back(AllReactionSquares(*p.model, 0.1));
    Eigen::VectorXd qd(6);
    qd << l1, 0.0, 0.0, 2.0 * l1 + l2, 0.0, 0.0;
    p.terminal_cost.push_back(
        TerminalCoordinates(*p.model, {}, Eigen::VectorXd::Constant(6, 100.0), qd));
    p.terminal_cost.push_back(TerminalVelocities(*p.model, {}, Eigen::VectorXd::Constant(6, 100.0),
                                                 Eigen::VectorXd::Zero(6)));
  }
  return p;
}

Problem Chain(const std::string& id, int links, ControlKind kind, int n) {
  Problem p = Base(id, "Chain of " + std::to_string(links) + " links hanging from a ground pin",
                   kind, n);
  p.model = Share(dae::MakeChain(links));
  for (int i = 0; i < links; ++i) {
    p.held_q.push_back(3 * i + 2);
    p.held_v.push_back(3 * i + 2);
  }
  p.running_cost.push_back(ControlSquares(*p.model, 1.0));
  p.running_cost.push_back(AllReactionSquares(*p.model, 0.01));
  std::vector<std::string> angles, rates;
  for (int i = 0; i < links; ++i) {
    angles.push_back("link" + std::to_string(i + 1) + ".theta");
    rates.push_back("link" + std::to_string(i + 1) + ".omega");
  }
  p.terminal_cost.push_back(TerminalCoordinates(*p.model, angles,
                                                Eigen::VectorXd::Constant(links, 100.0),
                                                Eigen::VectorXd::Constant(links, -kPi / 2.0)));
  p.terminal_cost.push_back(TerminalVelocities(*p.model, rates,
                                               Eigen::VectorXd::Constant(links, 100.0),
                                               Eigen::VectorXd::Zero(links)));
  return p;
}

}  // namespace

std::vector<std::string> CatalogueProblemIds() {
  return {"SM-1a", "SM-1b", "SM-1c", "PD-2a", "PD-2b", "MP-3a", "MP-3b",
          "CH-2",  "CH-4",  "CH-8",  "CH-16", "CH-32", "CH-64"};
}

Problem MakeCatalogueProblem(const std::string& id, ControlKind kind, int intervals) {
  if (id == "SM-1a" || id == "SM-1b" || id == "SM-1c") return SlidingMasses(id, kind, intervals);
  if (id == "PD-2a" || id == "PD-2b") return Pendulum(id, kind, intervals);
  if (id == "MP-3a" || id == "MP-3b") return Manipulator(id, kind, intervals);
  if (id.rfind("CH-", 0) == 0) {
    int links = 0;
    try {
      links = std::stoi(id.substr(3));
    } catch (const std::exception&) {
      links = 0;
    }
    if (links >= 1) return Chain(id, links, kind, intervals);
  }
  std::string known;
  for (const auto& k : CatalogueProblemIds()) known += (known.empty() ? "" : ", ") + k;
  throw common::InputError("catalogue", "unknown problem '" + id + "' (known: " + known + ")");
}

double CatalogueReferenceCost(const std::string& id) {
  if (id == "SM-1a" || id == "SM-1b" || id == "PD-2a" || id == "MP-3a") return 0.0;
  if (id == "SM-1c") return 4.1308424976;
  if (id == "PD-2b") return 4909.7387614;
  if (id == "MP-3b") return 92.147570313;
  return NAN;
}

}  // namespace ocp
