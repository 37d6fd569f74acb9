# MP-3a: two-link manipulator hanging from a ground pin, control cost only: u* = 0, J* = 0
# (Suh 5.3, docs/catalogue.md §4). shoulder.fx/fy: force of the ground on link1; elbow.fx/fy: force
# of link2 on link1.
name: mp-3a
description: "Two-link manipulator (Suh 5.3), cost u1^2 + u2^2: u* = 0, J* = 0"
parameters:
  m1: 1            # link masses
  m2: 1
  l1: 0.5          # half-lengths
  l2: 0.5
  th1: -pi/3       # initial absolute link angles
  th2: -pi/6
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
  parameterization: piecewise_linear
  intervals: 100
  initial_guess: {u1: 0, u2: 0}
cost:
  running:
    - {type: control, inputs: all, weight: 1}
# Solver: u* = 0 is the initial guess: L-BFGS stops at iteration 0 with a zero gradient.
# gradient_tolerance 1e-6 on the relative stationarity norm s: near the optimum
# J - J* ~ (s max(1, |J|))^2 / (2 mu), mu >= 1 the curvature in the control's L2 metric (the
# u^2 weight), i.e. below 1e-8 of J, under the 1e-8 .. 1e-6 error of the 100-interval
# control; rtol 1e-9 keeps J and its gradient accurate enough for s = 1e-6 (docs/design.md §4.5).
solver:
  method: lbfgs
  max_iterations: 200
  gradient_tolerance: 1e-6
  integrator: {formulation: ggl, rtol: 1e-9, atol: 1e-11}
reference: {model: manipulator}
