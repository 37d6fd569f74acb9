# SM-1c: two sliding masses on springs, constrained to equal displacement (Suh 5.1,
# docs/catalogue.md §2). Each mass slides along x on a translational guide; its spring is a
# zero-length spring to the ground origin (on the guide line), so it pulls with -k x.
# The tie is Phi = mass1.x - mass2.x = 0 (Suh prints x2 - x1: tie.f is minus his lambda; the
# cost squares it). guideK.fn carries the weight m_K g.
name: sm-1c
description: "Two sliding masses (Suh 5.1), cost u^2 + tie force^2, linear-quadratic"
parameters: {m1: 0.5, k1: 1, m2: 0.5, k2: 10, x0: 1, v0: 0}
bodies:
  mass1: {mass: m1, inertia: m1/6, position: [x0, 0], velocity: [v0, 0]}  # a unit square block
  mass2: {mass: m2, inertia: m2/6, position: [x0, 0], velocity: [v0, 0]}
joints:
  # The ground carries the guide's axis (through the origin, along x); the mass centre stays on it.
  guide1: {type: translational, body: ground, axis: [1, 0], other: mass1}
  guide2: {type: translational, body: ground, axis: [1, 0], other: mass2}
  tie: {type: linear, terms: {mass1.x: 1, mass2.x: -1}}
forces:
  spring1: {type: spring, body: mass1, other: ground, stiffness: k1, rest_length: 0}
  spring2: {type: spring, body: mass2, other: ground, stiffness: k2, rest_length: 0}
inputs:
  u: {type: force_x, body: mass1}
initial_state:
  hold: [mass1.x, mass1.vx]
horizon: {t0: 0, tf: 1}
control:
  parameterization: cubic_spline   # why: the solver comment below
  intervals: 100
  initial_guess: {u: 0}
cost:
  running:
    - {type: control, inputs: [u], weight: 1}
    - {type: reaction, joints: [tie], weight: 1}
# Control and solver: a cubic spline integrated straight across its nodes (C2 there: no
# restart, no re-projection of the adjoint). Against the piecewise-linear control with a
# restart at every node it solves several times faster, with u within 7e-8 of the exact
# linear-quadratic optimum instead of 7e-5, J 5e-9 off (docs/benchmarks.md §4, §5).
# L-BFGS converges in a few iterations (7; linear-quadratic problem).
# gradient_tolerance 1e-6 on the relative stationarity norm s: near the optimum
# J - J* ~ (s max(1, |J|))^2 / (2 mu), mu >= 1 the curvature in the control's L2 metric (the
# u^2 weight), i.e. below 1e-8 of J; rtol 1e-9 keeps J and its gradient accurate enough for
# s = 1e-6 (docs/design.md §4.5).
solver:
  method: lbfgs
  max_iterations: 200
  gradient_tolerance: 1e-6
  # checkpoint_steps: the whole horizon (~190 steps) in one checkpoint interval; IDAS allocates
  # that many points per objective (5000: 38 ms a solve instead of 32, same J).
  integrator: {formulation: ggl, rtol: 1e-9, atol: 1e-11, restart_at_continuous_nodes: false,
               checkpoint_steps: 1000}
reference: {model: sliding_masses}
