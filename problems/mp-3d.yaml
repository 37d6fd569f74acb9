# MP-3d: MP-3b with a torsional spring between the ground and link1 (torque -k theta1 on link1,
# rest angle 0, no damping) whose stiffness k in [0, 200] N m/rad is a design variable optimised
# together with the control (co-design, docs/free-time-and-codesign.md; issue 15). At the start
# k = 0, where the problem is MP-3b. dJ/dk comes from the same adjoint solve as dJ/dc: the
# parameter integral int a_v^T (d f / dk) dt = int a_v,theta1 theta1 dt (the spring's torque is
# -k theta1).
name: mp-3d
description: "MP-3b plus a torsional spring ground-link1 of stiffness k in [0, 200] N m/rad, optimised with the control"
parameters:
  m1: 1            # link masses
  m2: 1
  l1: 0.5          # half-lengths
  l2: 0.5
  th1: -pi/3       # initial absolute link angles
  th2: -pi/6
  alpha: 100       # terminal weights
  beta: 100
variables:             # co-design: optimised with the control coefficients
  k: {start: 0, lower: 0, upper: 200, scale: 100}   # spring stiffness [N m/rad]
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
forces:
  spring: {type: torsional, body: link1, other: ground, stiffness: k, rest_angle: 0}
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
# Control as MP-3b's (its comments say why: a cubic spline on 120 intervals, restarted at every
# node). No mesh or accuracy continuation: the design moves the problem itself. The relative
# stationarity norm covers k too (metric diag(scale^2) beside the control's Gram matrix); at
# rtol 1e-9 J's noise stopped L-BFGS at 1.6e-6 (NO_PROGRESS), at rtol 1e-10 at 1.7e-7, so the
# file asks for 1e-6 at rtol 1e-10: CONVERGENCE in 100 iterations, J = 43.03204112,
# k = 19.50378 N m/rad, k within 1e-7 and J within 1e-10 of the NO_PROGRESS points
# (docs/free-time-and-codesign.md §4).
solver:
  method: lbfgs
  max_iterations: 200
  gradient_tolerance: 1e-6
  integrator: {formulation: ggl, rtol: 1e-10, atol: 1e-12}
# `dmoc reference`: the minimal-coordinate Radau IIA collocation reference, k an unknown of it.
reference: {model: manipulator}
