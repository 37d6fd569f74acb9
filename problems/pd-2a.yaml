# PD-2a: simple pendulum, control cost only: u* = 0 (the rod swings freely), J* = 0
# (Suh 5.2, docs/catalogue.md §3). Multipliers pin.fx, pin.fy: force of the ground on the rod.
name: pd-2a
description: Simple pendulum (Suh 5.2), cost u^2, no terminal penalty
parameters:
  m: 10            # rod mass
  l: 1             # half-length: centre of mass to pin
  theta0: -0.5236  # initial angle
  omega0: 1        # initial angular velocity
gravity: [0, -9.81]
bodies:
  rod:
    mass: m
    inertia: m*l^2/3
    position: [l*cos(theta0), l*sin(theta0)]
    angle: theta0
    velocity: [-l*sin(theta0)*omega0, l*cos(theta0)*omega0]
    angular_velocity: omega0
joints:
  pin: {type: revolute, body: rod, point: [-l, 0], other: ground, other_point: [0, 0]}
inputs:
  u: {type: torque, body: rod}
initial_state:
  hold: [rod.theta, rod.omega]
horizon: {t0: 0, tf: 1}
control:
  parameterization: piecewise_linear
  intervals: 100
  initial_guess: {u: 0}
cost:
  running:
    - {type: control, inputs: [u], weight: 1}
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
reference: {model: pendulum}
