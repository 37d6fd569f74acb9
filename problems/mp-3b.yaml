# MP-3b: two-link manipulator swung to the horizontal and stopped there, with a reaction-force
# cost (Suh 5.3, docs/catalogue.md §4). shoulder.fx/fy: force of the ground on link1; elbow.fx/fy:
# force of link2 on link1.
name: mp-3b
description: "Two-link manipulator (Suh 5.3), cost u^2 + 0.1 |joint forces|^2, swing to horizontal at rest"
parameters:
  m1: 1            # link masses
  m2: 1
  l1: 0.5          # half-lengths
  l2: 0.5
  th1: -pi/3       # initial absolute link angles
  th2: -pi/6
  alpha: 100       # terminal weights
  beta: 100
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
  parameterization: cubic_spline   # on 120 intervals; why: the solver comment below
  intervals: 120
  initial_guess: {u1: 0, u2: 0}
cost:
  running:
    - {type: control, inputs: all, weight: 1}
    - {type: reaction, joints: all, weight: 0.1}
  terminal:            # arm horizontal, at rest
    - type: position
      target: {link1.x: l1, link1.y: 0, link1.theta: 0, link2.x: 2*l1 + l2, link2.y: 0, link2.theta: 0}
      weight: alpha
    - {type: velocity, velocities: all, target: 0, weight: beta}
# Control and solver: a cubic spline on 120 intervals, restarted at every node (the default),
# gradient_tolerance 1e-8 on the relative stationarity norm. Against the reference every column
# of the trajectory is within 7.9e-7 of its largest value over the whole horizon (u 7e-7; the
# spline's error falls as h^4 and sits where u turns fast, near tf: N = 100 leaves u 3e-6 off),
# J 4.5e-9 off; the piecewise-linear control on 100 intervals leaves u 6e-4 off
# (docs/benchmarks.md §5). Integrated straight across the nodes the spline is cheaper, but
# whether L-BFGS then converges or stops with NO_PROGRESS at a relative stationarity norm of
# 2e-6 .. 1.6e-5 turns on the last digit of atol: without restarts J is far noisier in c and a
# line search sees it (docs/benchmarks.md §4).
# L-BFGS converges in 90 .. 100 iterations (the terminal penalties make it ill-conditioned;
# Newton-CG needs fewer iterations but more solves), within 200. J - J* ~ (s max(1, |J|))^2 /
# (2 mu), mu >= 1 the curvature in the control's L2 metric, so gradient_tolerance 1e-8 is for u,
# not for J; rtol 1e-9 keeps J and its gradient accurate enough for it (docs/design.md §4.5).
solver:
  method: lbfgs
  max_iterations: 200
  gradient_tolerance: 1e-8
  integrator: {formulation: ggl, rtol: 1e-9, atol: 1e-11}
reference: {model: manipulator}
