# PD-2b: simple pendulum with a reaction-force cost and a terminal penalty (Suh 5.2,
# docs/catalogue.md §3). Multipliers pin.fx, pin.fy are the force the ground exerts on the rod.
name: pd-2b
description: Simple pendulum (Suh 5.2), cost u^2 + |pin force|^2, swing to theta = -1.57 at rest
parameters:
  m: 10            # rod mass
  l: 1             # half-length: centre of mass to pin
  theta0: -0.5236  # initial angle
  omega0: 1        # initial angular velocity
  theta_d: -1.57   # target angle
  alpha: 100       # terminal weight on positions
  beta: 100        # terminal weight on velocities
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
  parameterization: cubic_spline   # C2, N + 3 coefficients; why: the solver comment below
  intervals: 100
  initial_guess: {u: 0}
cost:
  running:                       # J = h + 1/2 * integral of the sum of these
    - {type: control, inputs: [u], weight: 1}
    - {type: reaction, joints: [pin], weight: 1}
  terminal:                      # each h = weight/2 * sum (x(tf) - target)^2
    - type: position
      target: {rod.x: l*cos(theta_d), rod.y: l*sin(theta_d), rod.theta: theta_d}
      weight: alpha
    - {type: velocity, velocities: all, target: 0, weight: beta}
# Control and solver: a cubic spline integrated straight across its nodes (it is C2 there, so
# no restart, no re-projection of the adjoint; checkpoint_steps 1000 keeps the whole horizon,
# ~530 steps at the initial guess, in one checkpoint interval: IDAS allocates that many points
# per objective, so a much larger interval costs time for nothing). Against the piecewise-linear
# control with a restart at every node it solves several times faster, and the trajectories match
# the minimal-coordinate reference to 6e-8 of their largest values instead of 9e-5 (J 1e-10
# off; docs/benchmarks.md §4, §5).
# gradient_tolerance 1e-8 on the relative stationarity norm s, because the flat directions of
# J (which move u but hardly J) converge last: at 1e-6 u is still 8e-5 off, at 1e-7 4e-6. L-BFGS
# converges in 8 iterations; rtol 1e-9 keeps J and its gradient accurate enough for that.
solver:
  method: lbfgs
  max_iterations: 200
  gradient_tolerance: 1e-8
  integrator: {formulation: ggl, rtol: 1e-9, atol: 1e-11, restart_at_continuous_nodes: false,
               checkpoint_steps: 1000}
reference: {model: pendulum}
