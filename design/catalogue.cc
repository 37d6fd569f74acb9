#include "design/catalogue.h"

#include <cmath>
#include <limits>

#include "common/input_error.h"

namespace design {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Assembly guess of a four-bar (ground pivots o2, o4; crank angle t2; lengths l1 crank, l2
// coupler, l3 rocker): B left of the line A -> O4 (the branch of both catalogue problems).
// Returns the coupler and rocker angles; the Newton of the analysis refines them.
void FourBarGuess(const Eigen::Vector2d& o2, const Eigen::Vector2d& o4, double t2, double l1,
                  double l2, double l3, double* t3, double* t4) {
  const Eigen::Vector2d a = o2 + l1 * Eigen::Vector2d(std::cos(t2), std::sin(t2));
  const Eigen::Vector2d d = o4 - a;
  const double dist = d.norm();
  const double along = (l2 * l2 - l3 * l3 + dist * dist) / (2 * dist);
  const double across = std::sqrt(std::max(0.0, l2 * l2 - along * along));
  const Eigen::Vector2d u = d / dist, perp(-u.y(), u.x());
  const Eigen::Vector2d b = a + along * u + across * perp;
  *t3 = std::atan2(b.y() - a.y(), b.x() - a.x());
  *t4 = std::atan2(b.y() - o4.y(), b.x() - o4.x());
}

// Body guess of a link from point p0 at angle t with the centre of mass at offset c (link frame).
Eigen::Vector3d LinkGuess(const Eigen::Vector2d& p0, double t, const Eigen::Vector2d& c) {
  const Eigen::Vector2d r = p0 + dae::Rotation(t) * c;
  return {r.x(), r.y(), t};
}

}  // namespace

MechanismDefinition Ds1Mechanism() {
  return MechanismDefinition(9, [](const auto& b) {
    using T = typename std::decay_t<decltype(b)>::Scalar;
    using std::cos;
    using std::sin;
    MechanismData<T> m;
    const T l1 = b[0], l2 = b[1], l3 = b[2];
    const Vec2<T> o2(T(0.0), b[5]);
    const Vec2<T> o4 = o2 + T(10.0) * Vec2<T>(cos(b[3]), sin(b[3]));
    // Links with the x axis along the link and the centre of mass at the middle; DS-1 is
    // kinematic (masses and inertias do not enter the functionals), unit values keep M regular.
    m.bodies = {{"crank", T(1.0), T(1.0)}, {"coupler", T(1.0), T(1.0)}, {"rocker", T(1.0), T(1.0)}};
    const T zero(0.0);
    m.joints = {{"O2", 0, Vec2<T>(-l1 / 2, zero), kGround, o2},
                {"A", 0, Vec2<T>(l1 / 2, zero), 1, Vec2<T>(-l2 / 2, zero)},
                {"B", 1, Vec2<T>(l2 / 2, zero), 2, Vec2<T>(l3 / 2, zero)},
                {"O4", 2, Vec2<T>(-l3 / 2, zero), kGround, o4}};
    m.drivers = {{"crank", 0, kGround, b[3] + b[4], 1.0}};
    m.points = {{"P", 1, Vec2<T>(l2 / 2 + b[6] * cos(b[7]), b[6] * sin(b[7]))}};
    // Guess at the first grid point, alpha = -20 degrees.
    const Eigen::Vector2d o2d(Value(o2.x()), Value(o2.y())), o4d(Value(o4.x()), Value(o4.y()));
    const double t2 = Value(b[3] + b[4]) - 0.3490658503988659;
    double t3 = 0.0, t4 = 0.0;
    FourBarGuess(o2d, o4d, t2, Value(l1), Value(l2), Value(l3), &t3, &t4);
    const Eigen::Vector2d a = o2d + Value(l1) * Eigen::Vector2d(std::cos(t2), std::sin(t2));
    m.bodies[0].guess = LinkGuess(o2d, t2, {Value(l1) / 2, 0.0});
    m.bodies[1].guess = LinkGuess(a, t3, {Value(l2) / 2, 0.0});
    m.bodies[2].guess = LinkGuess(o4d, t4, {Value(l3) / 2, 0.0});
    return m;
  });
}

DesignProblem Ds1Problem() {
  DesignProblem p;
  p.id = "DS-1";
  p.mechanism = Ds1Mechanism();
  p.grid = InputGrid::Uniform(-0.3490658503988659, 0.3490658503988659, 19, false);
  p.variable_names = {"b1", "b2", "b3", "b4", "b5", "b6", "b7", "b8", "b9"};
  p.start.resize(9);
  p.start << 3, 12, 12, 0, 0, -16.18, 5, 0.5, 0.7;
  p.lower.setConstant(9, -kInf);
  p.upper.setConstant(9, kInf);
  p.lower[0] = 1.0;   // b1 >= 1
  p.lower[1] = 1e-3;  // b2 > 0
  p.lower[2] = 1e-3;  // b3 > 0
  p.lower[6] = 0.0;   // 0 <= b7 <= 20
  p.upper[6] = 20.0;
  p.lower[7] = 0.0;   // b8 >= 0
  p.cost = Functional::Design("max_deviation", [](const auto& b) { return b[8]; });
  auto y_above = [](const auto& x) { return x.Point("P").p.y() - x.b[8]; };
  auto y_below = [](const auto& x) { return -x.Point("P").p.y() - x.b[8]; };
  Eigen::VectorXd ends = Eigen::VectorXd::Zero(19);
  ends[0] = -1.0;
  ends[18] = 1.0;
  auto x_p = [](const auto& x) { return x.Point("P").p.x(); };
  auto travel = [](const auto& s, const auto&) { return 4.0 - s; };
  p.constraints = {
      {Functional::GridPoint("deviation_above", y_above)},
      {Functional::GridPoint("deviation_below", y_below)},
      {Functional::WeightedSum("travel", ends, x_p, travel)},
      {Functional::Design("crank_long_coupler",
                          [](const auto& b) { return b[1] - b[2] + b[0] - 10.0; })},
      {Functional::Design("crank_long_rocker",
                          [](const auto& b) { return b[2] - b[1] + b[0] - 10.0; })},
      {Functional::Design("crank_short", [](const auto& b) { return b[0] + 10.0 - b[1] - b[2]; })},
  };
  return p;
}

MechanismDefinition Ds5Mechanism() {
  return MechanismDefinition(3, [](const auto& b) {
    using T = typename std::decay_t<decltype(b)>::Scalar;
    const double l1 = 0.0254, l2 = 0.1016, l3 = 0.0762, ground = 0.0762;
    const double m1 = 0.04588, m2 = 0.1084, i2 = 3.208e-4, m3 = 0.06602, i3 = 6.779e-5;
    // The crank turns at constant speed about its centre of mass: its inertia enters only the
    // input torque. Assumed that of a uniform bar about its end.
    const double i1 = m1 * l1 * l1 / 3.0;
    // Rocker with the counterweight b1 at (-b2, b3) of the rocker's frame (origin O4, x to B).
    const T mass = m3 + b[0];
    const Vec2<T> weight(-b[1], b[2]);
    const Vec2<T> rocker_cm(T(l3 / 2), T(0.0));
    const Vec2<T> c = (T(m3) * rocker_cm + b[0] * weight) / mass;
    const T inertia = i3 + m3 * (rocker_cm - c).squaredNorm() + b[0] * (weight - c).squaredNorm();
    MechanismData<T> m;
    m.bodies = {{"crank", T(m1), T(i1)}, {"coupler", T(m2), T(i2)}, {"rocker", mass, inertia}};
    const T zero(0.0);
    m.joints = {{"O2", 0, Vec2<T>(zero, zero), kGround, Vec2<T>(zero, zero)},
                {"A", 0, Vec2<T>(T(l1), zero), 1, Vec2<T>(T(-l2 / 2), zero)},
                {"B", 1, Vec2<T>(T(l2 / 2), zero), 2, Vec2<T>(l3 - c.x(), -c.y())},
                {"O4", 2, Vec2<T>(-c.x(), -c.y()), kGround, Vec2<T>(T(ground), zero)}};
    m.drivers = {{"crank", 0, kGround, zero, 1.0}};
    double t3 = 0.0, t4 = 0.0;
    FourBarGuess({0.0, 0.0}, {ground, 0.0}, 0.0, l1, l2, l3, &t3, &t4);
    const Eigen::Vector2d cd(Value(c.x()), Value(c.y()));
    m.bodies[0].guess = {0.0, 0.0, 0.0};
    m.bodies[1].guess = LinkGuess({l1, 0.0}, t3, {l2 / 2, 0.0});
    m.bodies[2].guess = LinkGuess({ground, 0.0}, t4, cd);
    return m;
  });
}

Ds5Forces Ds5RmsForces(const Eigen::VectorXd& b, int grid_points) {
  InputGrid grid = InputGrid::Uniform(0.0, 2 * M_PI, grid_points, true);
  grid.rates.alpha_rate = kDs5Omega;
  DesignEvaluation e(Ds5Mechanism(), grid, b);
  auto rms = [&](auto h) {
    return std::sqrt(grid.weights.dot(e.PointValues(Functional::GridPoint("h", h))) / (2 * M_PI));
  };
  Ds5Forces f;
  f.f1 = rms([](const auto& x) { return x.JointForce("O2").squaredNorm(); });
  f.f4 = rms([](const auto& x) { return x.JointForce("O4").squaredNorm(); });
  f.shaking = rms([](const auto& x) {
    return (x.JointForce("O2") + x.JointForce("O4")).squaredNorm();
  });
  return f;
}

DesignProblem Ds5Problem(int grid_points) {
  DesignProblem p;
  p.id = "DS-5";
  p.mechanism = Ds5Mechanism();
  p.grid = InputGrid::Uniform(0.0, 2 * M_PI, grid_points, true);
  p.grid.rates.alpha_rate = kDs5Omega;
  p.variable_names = {"b1", "b2", "b3"};
  p.start = Eigen::Vector3d(0.30, 0.0, 0.0);
  p.lower = Eigen::Vector3d(0.0, -0.1, -0.1);
  p.upper = Eigen::Vector3d(2.0, 0.1, 0.1);
  // The RMS forces change ~1000 times faster per metre of counterweight offset than per kilogram.
  p.scale = Eigen::Vector3d(1.0, 1e-3, 1e-3);
  const Ds5Forces unbalanced = Ds5RmsForces(Eigen::Vector3d::Zero(), grid_points);
  auto rms = [](const auto& i, const auto&) { return sqrt(i / (2 * M_PI)); };
  auto f1 = [](const auto& x) { return x.JointForce("O2").squaredNorm(); };
  auto f4 = [](const auto& x) { return x.JointForce("O4").squaredNorm(); };
  auto shaking = [](const auto& x) {
    return (x.JointForce("O2") + x.JointForce("O4")).squaredNorm();
  };
  const double limit1 = 1.25 * unbalanced.f1, limit4 = 1.25 * unbalanced.f4;
  p.cost = Functional::Integral("shaking_rms", shaking, rms);
  p.constraints = {
      {Functional::Integral("bearing1_rms", f1,
                            [rms, limit1](const auto& i, const auto& b) { return rms(i, b) - limit1; })},
      {Functional::Integral("bearing4_rms", f4,
                            [rms, limit4](const auto& i, const auto& b) { return rms(i, b) - limit4; })},
  };
  return p;
}

DesignProblem CatalogueProblem(const std::string& id) {
  if (id == "DS-1" || id == "ds-1") return Ds1Problem();
  if (id == "DS-5" || id == "ds-5") return Ds5Problem();
  throw common::InputError("design problem '" + id + "'", "unknown (DS-1, DS-5)");
}

}  // namespace design
