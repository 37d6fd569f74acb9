# PD-2c: PD-2b with the terminal penalty replaced by hard terminal equalities theta(tf) = -1.57,
# omega(tf) = 0 (issue 15, docs/constrained-control.md §5). Multipliers pin.fx, pin.fy are the
# force the ground exerts on the rod.
name: pd-2c
description: Simple pendulum (Suh 5.2), cost u^2 + |pin force|^2, hard terminal theta = -1.57 at rest
parameters:
  m: 10            # rod mass
  l: 1             # half-length: centre of mass to pin
  theta0: -0.5236  # initial angle
  omega0: 1        # initial angular velocity
  theta_d: -1.57   # target angle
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
  hold: [rod.theta, rod.omega]   # given; x, y and their rates follow from the pin
horizon: {t0: 0, tf: 1}
control:
  parameterization: cubic_spline   # as PD-2b: C2, integrated straight across its nodes
  intervals: 100
  initial_guess: {u: 0}
cost:
  running:                       # J = 1/2 * integral of the sum of these
    - {type: control, inputs: [u], weight: 1}
    - {type: reaction, joints: [pin], weight: 1}
constraints:                     # g(x(tf)) = value, each gradient by its own adjoint solve
  theta_end: {terminal: rod.theta, equals: theta_d}
  omega_end: {terminal: rod.omega, equals: 0}
# IPOPT (limited-memory Hessian) on J and the two functionals with their adjoint gradients.
# The equalities hold to constraint_tolerance; gradient_tolerance is on the relative
# stationarity norm of the Lagrangian (ocp/constrained_solve.h), which IPOPT's quasi-Newton
# steps bring to ~5e-7 before the integration noise of J and g (rtol 1e-9) stops them
# (docs/constrained-control.md §4); the integrator as PD-2b's.
solver:
  method: ipopt
  max_iterations: 200
  gradient_tolerance: 1e-6
  constraint_tolerance: 1e-8
  integrator: {formulation: ggl, rtol: 1e-9, atol: 1e-11, restart_at_continuous_nodes: false,
               checkpoint_steps: 1000}
# `dmoc reference`: the minimal-coordinate Radau IIA collocation reference (terminal equalities).
reference: {model: pendulum}
