# PD-2d: minimum-time swing of PD-2b's pendulum (m = 10, l = 1) from hanging at rest
# (theta = -pi/2) to theta = -pi/2 + 1 at rest, |u| <= 150 N m, J = tf + 1e-3 * 1/2 int u^2
# (issue 15; docs/free-time-and-codesign.md §5, docs/constrained-control.md §7). The small
# control cost makes the optimal control continuous and unique (the torque limit does not bind).
name: pd-2d
description: "Minimum-time swing of the PD-2b pendulum to theta = -pi/2 + 1 at rest, |u| <= 150 N m, J = tf + 1e-3/2 int u^2"
parameters:
  m: 10
  l: 1               # half-length: centre of mass to pin
  theta0: -pi/2
  theta_d: -pi/2 + 1.0
  epsilon: 1e-3      # control weight: J = tf + epsilon/2 int u^2
bodies:
  rod:
    mass: m
    inertia: m*l^2/3
    position: [l*cos(theta0), l*sin(theta0)]
    angle: theta0
joints:
  pin: {type: revolute, body: rod, point: [-l, 0], other: ground, other_point: [0, 0]}
inputs:
  u: {type: torque, body: rod}
initial_state:
  hold: [rod.theta, rod.omega]
horizon: {t0: 0, tf: free, start: 1.0, lower: 0.2, upper: 3}
control:
  parameterization: cubic_spline
  intervals: 100
  initial_guess: {u: 0}
  bounds: {u: [-150, 150]}
cost:
  running:
    - {type: control, inputs: [u], weight: epsilon}
  terminal:
    - {type: final_time, weight: 1}
constraints:
  theta_end: {terminal: rod.theta, equals: theta_d}
  omega_end: {terminal: rod.omega, equals: 0}
# IPOPT over z = [c, tf] with the terminal functionals' adjoint gradients (tf's from the time
# scaling of each functional's adjoint).
solver:
  method: ipopt
  max_iterations: 500
  gradient_tolerance: 1e-6
  constraint_tolerance: 1e-9
  integrator: {formulation: ggl, rtol: 1e-10, atol: 1e-12}
# `dmoc reference`: the minimal-coordinate Radau IIA collocation reference (free tf, torque bound).
reference: {model: pendulum}
