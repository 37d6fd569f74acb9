# PD-2e: PD-2d's minimum-time swing (m = 10, l = 1, from hanging at rest to theta = -pi/2 + 1
# at rest, |u| <= 150 N m, J = tf + 1e-3 * 1/2 int u^2) with the pivot force bounded,
# |pin force| <= 120 N: PD-2d's optimum reaches 126.9 N at t = 0.43, so the bound binds mid-swing.
# A path constraint together with a free final time (docs/free-time-and-codesign.md §6): its
# grid is uniform on [t0, tf] for every tf.
name: pd-2e
description: "PD-2d (minimum-time swing, free tf) with the pivot force bounded by 120 N"
parameters:
  m: 10
  l: 1               # half-length: centre of mass to pin
  theta0: -pi/2
  theta_d: -pi/2 + 1.0
  epsilon: 1e-3      # control weight: J = tf + epsilon/2 int u^2
  F_max: 120         # pivot force bound [N]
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
  intervals: 40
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
  # On the nodes and midpoints (grid = 2 x intervals): on the nodes alone the spline would bend
  # past the bound between them (docs/constrained-control.md §6.4).
  pin_force: {path: 'sqrt(pin.fx^2 + pin.fy^2)', upper: F_max, grid: 80}
# IPOPT over z = [c, tf] with every functional's adjoint gradient (tf's from the time scaling
# of each functional's adjoint up to its time); path constraints need a restart at every node
# and a segment within one checkpoint interval (docs/constrained-control.md §6.1).
solver:
  method: ipopt
  max_iterations: 500
  gradient_tolerance: 1e-6
  constraint_tolerance: 1e-8   # IPOPT relaxes the bounds by 1e-8: 1e-9 N stopped INFEASIBLE at 2.7e-9 N
  integrator: {formulation: ggl, rtol: 1e-10, atol: 1e-12, restart_at_continuous_nodes: true,
               checkpoint_steps: 1000}
# `dmoc reference`: the minimal-coordinate Radau IIA collocation reference (free tf, torque and
# force bounds).
reference: {model: pendulum}
