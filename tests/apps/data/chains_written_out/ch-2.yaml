# CH-2: chain of 2 uniform links hanging from a ground pin, an absolute torque on every link
# (scaling benchmark, docs/catalogue.md §5). joint1 holds link1 to the ground (joint1.fx/fy: force
# of the ground on link1); joint<k> joins link<k-1> to link<k> (force of link<k> on link<k-1>).
# Generated: the same pattern for every N.
name: ch-2
description: "Pendulum chain of 2 links, cost sum u^2 + 0.01 sum |joint forces|^2, links to -pi/2 at rest"
parameters:
  m: 1             # link mass
  l: 0.25          # half-length
  theta0: -pi/2 + 0.3   # initial angle of every link
  theta_d: -pi/2   # target angle of every link
  alpha: 100
  beta: 100
gravity: [0, -9.81]
bodies:
  link1: {mass: m, inertia: m*l^2/3, angle: theta0, position: [1*l*cos(theta0), 1*l*sin(theta0)]}
  link2: {mass: m, inertia: m*l^2/3, angle: theta0, position: [3*l*cos(theta0), 3*l*sin(theta0)]}
joints:
  joint1: {type: revolute, body: link1, point: [-l, 0], other: ground, other_point: [0, 0]}
  joint2: {type: revolute, body: link1, point: [l, 0], other: link2, other_point: [-l, 0]}
inputs:
  u1: {type: torque, body: link1}
  u2: {type: torque, body: link2}
initial_state:
  hold: [link1.theta, link2.theta,
         link1.omega, link2.omega]
horizon: {t0: 0, tf: 1}
control:
  parameterization: cubic_spline   # on 20 intervals; why: the solver comment below
  intervals: 20
  initial_guess: 0
cost:
  running:
    - {type: control, inputs: all, weight: 1}
    - {type: reaction, joints: all, weight: 0.01}
  terminal:
    - type: position
      coordinates: [link1.theta, link2.theta]
      target: theta_d
      weight: alpha
    - type: velocity
      velocities: [link1.omega, link2.omega]
      target: 0
      weight: beta
# Control: a cubic spline on 20 intervals (N + 3 = 23 coefficients per torque), integrated
# straight across its nodes (C2 there: no restart, no re-projection of the adjoint;
# checkpoint_steps 5000 keeps the horizon in one checkpoint interval). Against the
# piecewise-linear control on 50 intervals with a restart at every node it solves 1.5-2.5x
# faster with fewer coefficients and reaches the same J or a lower one (docs/benchmarks.md §4,
# §5). rtol 1e-10, not 1e-9: without restarts J is noisier in c, and at 1e-9 the line search of
# CH-16 stopped at that noise (NO_PROGRESS) before the tolerance.
# Solver: L-BFGS started from the Gauss-Newton model of the terminal penalties, rebuilt every
# 3 iterations (gauss_newton_interval; one forward and 2N backward solves each time): the
# chain's 2N terminal residuals make the Hessian's largest eigenvalues, which plain L-BFGS must
# learn pair by pair and plain Newton-CG meets with many CG steps. From u = 0 it takes several
# times less time than the better of plain L-BFGS and Newton-CG (docs/design.md §5.5,
# docs/benchmarks.md §8).
# CH-32 and CH-64 converge with neither and keep plain L-BFGS.
# gradient_tolerance 1e-6 on the relative stationarity norm s: J - J* ~ (s max(1, |J|))^2
# / (2 mu), mu >= 1 (the u^2 weight), below 1e-8 of J (CH-8: J at s = 1.4e-5 and at
# s = 4.7e-7 agree to 2e-9).
solver:
  method: lbfgs
  gauss_newton_interval: 3
  max_iterations: 2000
  max_evaluations: 6000
  gradient_tolerance: 1e-6
  integrator: {formulation: ggl, rtol: 1e-10, atol: 1e-12, restart_at_continuous_nodes: false,
               checkpoint_steps: 5000}
reference: {model: chain}
