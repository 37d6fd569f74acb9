// An independent minimal-coordinate four-bar (crank O2-A, coupler A-B, rocker O4-B) for checking
// the design layer's descriptor analyses: closed-form loop closure for the link angles, their
// rates and accelerations from the differentiated loop equation, and Newton-Euler per link for the
// bearing forces and the input torque. Shares no code with dae/ or design/: only problem data.
//
// Each link's frame has its origin at the link's first joint (O2, A, O4) and its x axis towards
// the second (A, B, B); a link's centre of mass and the coupler point are given in that frame.
// Forces: f_o2 of the ground on the crank, f_a of the coupler on the crank, f_b of the rocker on
// the coupler, f_o4 of the ground on the rocker; torque of the ground on the crank.
#pragma once

#include <array>

#include <Eigen/Core>

namespace problems {

struct FourBarLink {
  double mass = 1.0;
  double inertia = 1.0;  // about the centre of mass
  Eigen::Vector2d com = Eigen::Vector2d::Zero();  // in the link frame
};

struct FourBar {
  Eigen::Vector2d o2 = Eigen::Vector2d::Zero(), o4 = Eigen::Vector2d::Zero();
  double crank = 1.0, coupler = 1.0, rocker = 1.0;
  // +1: B to the left of the directed line A -> O4, -1: to the right.
  int branch = 1;
  std::array<FourBarLink, 3> links;  // crank, coupler, rocker
  Eigen::Vector2d coupler_point = Eigen::Vector2d::Zero();  // in the coupler frame
  Eigen::Vector2d gravity = Eigen::Vector2d::Zero();
};

struct FourBarState {
  bool assembled = false;
  std::array<double, 3> theta{}, omega{}, alpha{};  // crank, coupler, rocker
  Eigen::Vector2d a = Eigen::Vector2d::Zero(), b = Eigen::Vector2d::Zero();
  std::array<Eigen::Vector2d, 3> com, com_velocity, com_acceleration;
  Eigen::Vector2d point = Eigen::Vector2d::Zero(), point_velocity = Eigen::Vector2d::Zero();
  Eigen::Vector2d f_o2, f_a, f_b, f_o4;
  double torque = 0.0;
};

// The state at crank angle theta2 with crank rate omega2 and acceleration alpha2. assembled is
// false when the loop cannot close (|A - O4| outside [|l2 - l3|, l2 + l3]).
FourBarState SolveFourBar(const FourBar& m, double theta2, double omega2, double alpha2);

// The catalogue's mechanisms from docs/mechanism-design.md §5 at design b (problem data only).
FourBar Ds1FourBar(const Eigen::VectorXd& b);  // crank angle theta2 = b4 + b5 + alpha
FourBar Ds5FourBar(const Eigen::Vector3d& b);  // theta2 = omega t, omega = 10 pi rad/s

}  // namespace problems
