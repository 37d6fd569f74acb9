# MP-3c: MP-3b (two-link manipulator, cost u^2 + 0.1 |joint forces|^2) with the terminal
# penalties replaced by hard equalities link1.theta = link2.theta = 0, link1.omega = link2.omega
# = 0 (an independent set: the x, y of the links follow on the constraint manifold), and the
# shoulder bearing's force limited to 24 N on every control node (issue 15, docs/catalogue.md
# §7, docs/constrained-control.md §6). shoulder.fx/fy: force of the ground on link1.
name: mp-3c
description: "Two-link manipulator (Suh 5.3), cost u^2 + 0.1 |joint forces|^2, hard stop at the horizontal, |shoulder force| <= 24 N"
parameters:
  m1: 1            # link masses
  m2: 1
  l1: 0.5          # half-lengths
  l2: 0.5
  th1: -pi/3       # initial absolute link angles
  th2: -pi/6
  F_max: 24        # bound on the shoulder force [N]
gravity: [0, -9.81]
bodies:
  link1:
    mass: m1
    inertia: m1*l1^2/3
    position: [l1*cos(th1), l1*sin(th1)]
    angle: th1
  link2:
    mass: m2
    inertia: m2*l2^2/3
    position: [2*l1*cos(th1) + l2*cos(th2), 2*l1*sin(th1) + l2*sin(th2)]
    angle: th2
joints:
  shoulder: {type: revolute, body: link1, point: [-l1, 0], other: ground, other_point: [0, 0]}
  elbow: {type: revolute, body: link1, point: [l1, 0], other: link2, other_point: [-l2, 0]}
inputs:                # absolute torques
  u1: {type: torque, body: link1}
  u2: {type: torque, body: link2}
initial_state:
  hold: [link1.theta, link2.theta, link1.omega, link2.omega]
horizon: {t0: 0, tf: 1}
control:
  parameterization: cubic_spline   # on 120 intervals, as MP-3b
  intervals: 120
  initial_guess: {u1: 0, u2: 0}
cost:
  running:
    - {type: control, inputs: all, weight: 1}
    - {type: reaction, joints: all, weight: 0.1}
constraints:
  theta1_end: {terminal: link1.theta, equals: 0}
  theta2_end: {terminal: link2.theta, equals: 0}
  omega1_end: {terminal: link1.omega, equals: 0}
  omega2_end: {terminal: link2.omega, equals: 0}
  # One row per point of a grid of 240 intervals: the control's nodes and the midpoints between
  # them (on the nodes alone the optimiser bends the spline past 24 N between them: 35.7 N);
  # each point's gradient one adjoint solve started at it.
  shoulder: {path: sqrt(shoulder.fx^2 + shoulder.fy^2), upper: F_max, grid: 240}
solver:
  method: ipopt
  max_iterations: 300
  gradient_tolerance: 1e-6
  constraint_tolerance: 1e-8
  # checkpoint_steps above any control interval's steps: a grid point inside a forward segment
  # starts its adjoint from IDAS's stored steps of that segment (docs/constrained-control.md §6).
  integrator: {formulation: ggl, rtol: 1e-9, atol: 1e-11, checkpoint_steps: 1000}
reference: {model: manipulator}
