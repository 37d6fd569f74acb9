#include "problems/reference/four_bar.h"

#include <cmath>

#include <Eigen/LU>

namespace problems {

namespace {

Eigen::Vector2d Dir(double t) { return {std::cos(t), std::sin(t)}; }
Eigen::Vector2d Normal(double t) { return {-std::sin(t), std::cos(t)}; }
Eigen::Vector2d Rotate(double t, const Eigen::Vector2d& v) {
  return {std::cos(t) * v.x() - std::sin(t) * v.y(), std::sin(t) * v.x() + std::cos(t) * v.y()};
}

}  // namespace

FourBarState SolveFourBar(const FourBar& m, double theta2, double omega2, double alpha2) {
  FourBarState s;
  const double l1 = m.crank, l2 = m.coupler, l3 = m.rocker;
  // Loop closure: B on the circles about A (radius l2) and O4 (radius l3).
  s.a = m.o2 + l1 * Dir(theta2);
  const Eigen::Vector2d d = m.o4 - s.a;
  const double dist = d.norm();
  if (dist > l2 + l3 || dist < std::abs(l2 - l3) || dist == 0.0) return s;
  const double along = (l2 * l2 - l3 * l3 + dist * dist) / (2.0 * dist);
  const double across = std::sqrt(std::max(0.0, l2 * l2 - along * along));
  const Eigen::Vector2d u = d / dist, left(-u.y(), u.x());
  s.b = s.a + along * u + m.branch * across * left;
  const double t2 = theta2, t3 = std::atan2(s.b.y() - s.a.y(), s.b.x() - s.a.x()),
               t4 = std::atan2(s.b.y() - m.o4.y(), s.b.x() - m.o4.x());
  s.theta = {t2, t3, t4};
  // Rates: l1 w2 n2 + l2 w3 n3 = l3 w4 n4 dotted with e4 and e3 (n_i . e_j = sin(t_j - t_i)).
  const double w3 = -l1 * omega2 * std::sin(t4 - t2) / (l2 * std::sin(t4 - t3));
  const double w4 = l1 * omega2 * std::sin(t3 - t2) / (l3 * std::sin(t3 - t4));
  s.omega = {omega2, w3, w4};
  // Accelerations: l2 a3 n3 - l3 a4 n4 = -k with k the known terms.
  const Eigen::Vector2d k = l1 * (alpha2 * Normal(t2) - omega2 * omega2 * Dir(t2)) -
                            l2 * w3 * w3 * Dir(t3) + l3 * w4 * w4 * Dir(t4);
  const double a3 = -k.dot(Dir(t4)) / (l2 * std::sin(t4 - t3));
  const double a4 = k.dot(Dir(t3)) / (l3 * std::sin(t3 - t4));
  s.alpha = {alpha2, a3, a4};
  // Origins of the link frames, their velocities and accelerations.
  const Eigen::Vector2d acc_a = l1 * (alpha2 * Normal(t2) - omega2 * omega2 * Dir(t2));
  const Eigen::Vector2d vel_a = l1 * omega2 * Normal(t2);
  const Eigen::Vector2d origin[3] = {m.o2, s.a, m.o4};
  const Eigen::Vector2d origin_vel[3] = {Eigen::Vector2d::Zero(), vel_a, Eigen::Vector2d::Zero()};
  const Eigen::Vector2d origin_acc[3] = {Eigen::Vector2d::Zero(), acc_a, Eigen::Vector2d::Zero()};
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector2d r = Rotate(s.theta[i], m.links[i].com);
    const Eigen::Vector2d kr(-r.y(), r.x());
    s.com[i] = origin[i] + r;
    s.com_velocity[i] = origin_vel[i] + s.omega[i] * kr;
    s.com_acceleration[i] = origin_acc[i] + s.alpha[i] * kr - s.omega[i] * s.omega[i] * r;
  }
  const Eigen::Vector2d rp = Rotate(t3, m.coupler_point);
  s.point = s.a + rp;
  s.point_velocity = vel_a + w3 * Eigen::Vector2d(-rp.y(), rp.x());
  // Newton-Euler per link; unknowns x = [f_o2, f_a, f_b, f_o4, torque].
  Eigen::Matrix<double, 9, 9> e = Eigen::Matrix<double, 9, 9>::Zero();
  Eigen::Matrix<double, 9, 1> rhs;
  const Eigen::Matrix2d id = Eigen::Matrix2d::Identity();
  auto moment_row = [&](int row, int col, const Eigen::Vector2d& arm, double sign) {
    e(row, col) = -sign * arm.y();  // arm x f = arm_x f_y - arm_y f_x
    e(row, col + 1) = sign * arm.x();
  };
  // Crank: f_o2 + f_a; moments about its centre of mass; the torque.
  e.block<2, 2>(0, 0) = id;
  e.block<2, 2>(0, 2) = id;
  moment_row(2, 0, m.o2 - s.com[0], 1.0);
  moment_row(2, 2, s.a - s.com[0], 1.0);
  e(2, 8) = 1.0;
  // Coupler: -f_a + f_b.
  e.block<2, 2>(3, 2) = -id;
  e.block<2, 2>(3, 4) = id;
  moment_row(5, 2, s.a - s.com[1], -1.0);
  moment_row(5, 4, s.b - s.com[1], 1.0);
  // Rocker: -f_b + f_o4.
  e.block<2, 2>(6, 4) = -id;
  e.block<2, 2>(6, 6) = id;
  moment_row(8, 4, s.b - s.com[2], -1.0);
  moment_row(8, 6, m.o4 - s.com[2], 1.0);
  for (int i = 0; i < 3; ++i) {
    rhs.segment<2>(3 * i) = m.links[i].mass * (s.com_acceleration[i] - m.gravity);
    rhs[3 * i + 2] = m.links[i].inertia * s.alpha[i];
  }
  const Eigen::Matrix<double, 9, 1> x = e.partialPivLu().solve(rhs);
  s.f_o2 = x.segment<2>(0);
  s.f_a = x.segment<2>(2);
  s.f_b = x.segment<2>(4);
  s.f_o4 = x.segment<2>(6);
  s.torque = x[8];
  s.assembled = true;
  return s;
}

FourBar Ds1FourBar(const Eigen::VectorXd& b) {
  FourBar m;
  m.crank = b[0];
  m.coupler = b[1];
  m.rocker = b[2];
  m.o2 = Eigen::Vector2d(0.0, b[5]);
  m.o4 = m.o2 + 10.0 * Dir(b[3]);
  m.branch = 1;
  // Kinematic problem: unit masses and inertias at the links' middles.
  m.links[0].com = {b[0] / 2, 0.0};
  m.links[1].com = {b[1] / 2, 0.0};
  m.links[2].com = {b[2] / 2, 0.0};
  m.coupler_point = Eigen::Vector2d(b[1], 0.0) + b[6] * Dir(b[7]);
  return m;
}

FourBar Ds5FourBar(const Eigen::Vector3d& b) {
  FourBar m;
  m.o2 = Eigen::Vector2d::Zero();
  m.o4 = Eigen::Vector2d(0.0762, 0.0);
  m.crank = 0.0254;
  m.coupler = 0.1016;
  m.rocker = 0.0762;
  m.branch = 1;
  m.links[0] = {0.04588, 0.04588 * 0.0254 * 0.0254 / 3.0, Eigen::Vector2d::Zero()};
  m.links[1] = {0.1084, 3.208e-4, Eigen::Vector2d(0.0508, 0.0)};
  // Rocker plus the point mass b1 at (-b2, b3): composite mass, centre and inertia.
  const double m3 = 0.06602, i3 = 6.779e-5;
  const Eigen::Vector2d c3(0.0381, 0.0), w(-b[1], b[2]);
  const double mass = m3 + b[0];
  const Eigen::Vector2d c = (m3 * c3 + b[0] * w) / mass;
  m.links[2] = {mass, i3 + m3 * (c3 - c).squaredNorm() + b[0] * (w - c).squaredNorm(), c};
  return m;
}

}  // namespace problems
