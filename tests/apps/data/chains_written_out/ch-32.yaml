# CH-32: chain of 32 uniform links hanging from a ground pin, an absolute torque on every link
# (scaling benchmark, docs/catalogue.md §5). joint1 holds link1 to the ground (joint1.fx/fy: force
# of the ground on link1); joint<k> joins link<k-1> to link<k> (force of link<k> on link<k-1>).
# Generated: the same pattern for every N.
name: ch-32
description: "Pendulum chain of 32 links, cost sum u^2 + 0.01 sum |joint forces|^2, links to -pi/2 at rest"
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
  link3: {mass: m, inertia: m*l^2/3, angle: theta0, position: [5*l*cos(theta0), 5*l*sin(theta0)]}
  link4: {mass: m, inertia: m*l^2/3, angle: theta0, position: [7*l*cos(theta0), 7*l*sin(theta0)]}
  link5: {mass: m, inertia: m*l^2/3, angle: theta0, position: [9*l*cos(theta0), 9*l*sin(theta0)]}
  link6: {mass: m, inertia: m*l^2/3, angle: theta0, position: [11*l*cos(theta0), 11*l*sin(theta0)]}
  link7: {mass: m, inertia: m*l^2/3, angle: theta0, position: [13*l*cos(theta0), 13*l*sin(theta0)]}
  link8: {mass: m, inertia: m*l^2/3, angle: theta0, position: [15*l*cos(theta0), 15*l*sin(theta0)]}
  link9: {mass: m, inertia: m*l^2/3, angle: theta0, position: [17*l*cos(theta0), 17*l*sin(theta0)]}
  link10: {mass: m, inertia: m*l^2/3, angle: theta0, position: [19*l*cos(theta0), 19*l*sin(theta0)]}
  link11: {mass: m, inertia: m*l^2/3, angle: theta0, position: [21*l*cos(theta0), 21*l*sin(theta0)]}
  link12: {mass: m, inertia: m*l^2/3, angle: theta0, position: [23*l*cos(theta0), 23*l*sin(theta0)]}
  link13: {mass: m, inertia: m*l^2/3, angle: theta0, position: [25*l*cos(theta0), 25*l*sin(theta0)]}
  link14: {mass: m, inertia: m*l^2/3, angle: theta0, position: [27*l*cos(theta0), 27*l*sin(theta0)]}
  link15: {mass: m, inertia: m*l^2/3, angle: theta0, position: [29*l*cos(theta0), 29*l*sin(theta0)]}
  link16: {mass: m, inertia: m*l^2/3, angle: theta0, position: [31*l*cos(theta0), 31*l*sin(theta0)]}
  link17: {mass: m, inertia: m*l^2/3, angle: theta0, position: [33*l*cos(theta0), 33*l*sin(theta0)]}
  link18: {mass: m, inertia: m*l^2/3, angle: theta0, position: [35*l*cos(theta0), 35*l*sin(theta0)]}
  link19: {mass: m, inertia: m*l^2/3, angle: theta0, position: [37*l*cos(theta0), 37*l*sin(theta0)]}
  link20: {mass: m, inertia: m*l^2/3, angle: theta0, position: [39*l*cos(theta0), 39*l*sin(theta0)]}
  link21: {mass: m, inertia: m*l^2/3, angle: theta0, position: [41*l*cos(theta0), 41*l*sin(theta0)]}
  link22: {mass: m, inertia: m*l^2/3, angle: theta0, position: [43*l*cos(theta0), 43*l*sin(theta0)]}
  link23: {mass: m, inertia: m*l^2/3, angle: theta0, position: [45*l*cos(theta0), 45*l*sin(theta0)]}
  link24: {mass: m, inertia: m*l^2/3, angle: theta0, position: [47*l*cos(theta0), 47*l*sin(theta0)]}
  link25: {mass: m, inertia: m*l^2/3, angle: theta0, position: [49*l*cos(theta0), 49*l*sin(theta0)]}
  link26: {mass: m, inertia: m*l^2/3, angle: theta0, position: [51*l*cos(theta0), 51*l*sin(theta0)]}
  link27: {mass: m, inertia: m*l^2/3, angle: theta0, position: [53*l*cos(theta0), 53*l*sin(theta0)]}
  link28: {mass: m, inertia: m*l^2/3, angle: theta0, position: [55*l*cos(theta0), 55*l*sin(theta0)]}
  link29: {mass: m, inertia: m*l^2/3, angle: theta0, position: [57*l*cos(theta0), 57*l*sin(theta0)]}
  link30: {mass: m, inertia: m*l^2/3, angle: theta0, position: [59*l*cos(theta0), 59*l*sin(theta0)]}
  link31: {mass: m, inertia: m*l^2/3, angle: theta0, position: [61*l*cos(theta0), 61*l*sin(theta0)]}
  link32: {mass: m, inertia: m*l^2/3, angle: theta0, position: [63*l*cos(theta0), 63*l*sin(theta0)]}
joints:
  joint1: {type: revolute, body: link1, point: [-l, 0], other: ground, other_point: [0, 0]}
  joint2: {type: revolute, body: link1, point: [l, 0], other: link2, other_point: [-l, 0]}
  joint3: {type: revolute, body: link2, point: [l, 0], other: link3, other_point: [-l, 0]}
  joint4: {type: revolute, body: link3, point: [l, 0], other: link4, other_point: [-l, 0]}
  joint5: {type: revolute, body: link4, point: [l, 0], other: link5, other_point: [-l, 0]}
  joint6: {type: revolute, body: link5, point: [l, 0], other: link6, other_point: [-l, 0]}
  joint7: {type: revolute, body: link6, point: [l, 0], other: link7, other_point: [-l, 0]}
  joint8: {type: revolute, body: link7, point: [l, 0], other: link8, other_point: [-l, 0]}
  joint9: {type: revolute, body: link8, point: [l, 0], other: link9, other_point: [-l, 0]}
  joint10: {type: revolute, body: link9, point: [l, 0], other: link10, other_point: [-l, 0]}
  joint11: {type: revolute, body: link10, point: [l, 0], other: link11, other_point: [-l, 0]}
  joint12: {type: revolute, body: link11, point: [l, 0], other: link12, other_point: [-l, 0]}
  joint13: {type: revolute, body: link12, point: [l, 0], other: link13, other_point: [-l, 0]}
  joint14: {type: revolute, body: link13, point: [l, 0], other: link14, other_point: [-l, 0]}
  joint15: {type: revolute, body: link14, point: [l, 0], other: link15, other_point: [-l, 0]}
  joint16: {type: revolute, body: link15, point: [l, 0], other: link16, other_point: [-l, 0]}
  joint17: {type: revolute, body: link16, point: [l, 0], other: link17, other_point: [-l, 0]}
  joint18: {type: revolute, body: link17, point: [l, 0], other: link18, other_point: [-l, 0]}
  joint19: {type: revolute, body: link18, point: [l, 0], other: link19, other_point: [-l, 0]}
  joint20: {type: revolute, body: link19, point: [l, 0], other: link20, other_point: [-l, 0]}
  joint21: {type: revolute, body: link20, point: [l, 0], other: link21, other_point: [-l, 0]}
  joint22: {type: revolute, body: link21, point: [l, 0], other: link22, other_point: [-l, 0]}
  joint23: {type: revolute, body: link22, point: [l, 0], other: link23, other_point: [-l, 0]}
  joint24: {type: revolute, body: link23, point: [l, 0], other: link24, other_point: [-l, 0]}
  joint25: {type: revolute, body: link24, point: [l, 0], other: link25, other_point: [-l, 0]}
  joint26: {type: revolute, body: link25, point: [l, 0], other: link26, other_point: [-l, 0]}
  joint27: {type: revolute, body: link26, point: [l, 0], other: link27, other_point: [-l, 0]}
  joint28: {type: revolute, body: link27, point: [l, 0], other: link28, other_point: [-l, 0]}
  joint29: {type: revolute, body: link28, point: [l, 0], other: link29, other_point: [-l, 0]}
  joint30: {type: revolute, body: link29, point: [l, 0], other: link30, other_point: [-l, 0]}
  joint31: {type: revolute, body: link30, point: [l, 0], other: link31, other_point: [-l, 0]}
  joint32: {type: revolute, body: link31, point: [l, 0], other: link32, other_point: [-l, 0]}
inputs:
  u1: {type: torque, body: link1}
  u2: {type: torque, body: link2}
  u3: {type: torque, body: link3}
  u4: {type: torque, body: link4}
  u5: {type: torque, body: link5}
  u6: {type: torque, body: link6}
  u7: {type: torque, body: link7}
  u8: {type: torque, body: link8}
  u9: {type: torque, body: link9}
  u10: {type: torque, body: link10}
  u11: {type: torque, body: link11}
  u12: {type: torque, body: link12}
  u13: {type: torque, body: link13}
  u14: {type: torque, body: link14}
  u15: {type: torque, body: link15}
  u16: {type: torque, body: link16}
  u17: {type: torque, body: link17}
  u18: {type: torque, body: link18}
  u19: {type: torque, body: link19}
  u20: {type: torque, body: link20}
  u21: {type: torque, body: link21}
  u22: {type: torque, body: link22}
  u23: {type: torque, body: link23}
  u24: {type: torque, body: link24}
  u25: {type: torque, body: link25}
  u26: {type: torque, body: link26}
  u27: {type: torque, body: link27}
  u28: {type: torque, body: link28}
  u29: {type: torque, body: link29}
  u30: {type: torque, body: link30}
  u31: {type: torque, body: link31}
  u32: {type: torque, body: link32}
initial_state:
  hold: [link1.theta, link2.theta, link3.theta, link4.theta, link5.theta, link6.theta, link7.theta, link8.theta, link9.theta, link10.theta, link11.theta, link12.theta, link13.theta, link14.theta, link15.theta, link16.theta, link17.theta, link18.theta, link19.theta, link20.theta, link21.theta, link22.theta, link23.theta, link24.theta, link25.theta, link26.theta, link27.theta, link28.theta, link29.theta, link30.theta, link31.theta, link32.theta,
         link1.omega, link2.omega, link3.omega, link4.omega, link5.omega, link6.omega, link7.omega, link8.omega, link9.omega, link10.omega, link11.omega, link12.omega, link13.omega, link14.omega, link15.omega, link16.omega, link17.omega, link18.omega, link19.omega, link20.omega, link21.omega, link22.omega, link23.omega, link24.omega, link25.omega, link26.omega, link27.omega, link28.omega, link29.omega, link30.omega, link31.omega, link32.omega]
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
      coordinates: [link1.theta, link2.theta, link3.theta, link4.theta, link5.theta, link6.theta, link7.theta, link8.theta, link9.theta, link10.theta, link11.theta, link12.theta, link13.theta, link14.theta, link15.theta, link16.theta, link17.theta, link18.theta, link19.theta, link20.theta, link21.theta, link22.theta, link23.theta, link24.theta, link25.theta, link26.theta, link27.theta, link28.theta, link29.theta, link30.theta, link31.theta, link32.theta]
      target: theta_d
      weight: alpha
    - type: velocity
      velocities: [link1.omega, link2.omega, link3.omega, link4.omega, link5.omega, link6.omega, link7.omega, link8.omega, link9.omega, link10.omega, link11.omega, link12.omega, link13.omega, link14.omega, link15.omega, link16.omega, link17.omega, link18.omega, link19.omega, link20.omega, link21.omega, link22.omega, link23.omega, link24.omega, link25.omega, link26.omega, link27.omega, link28.omega, link29.omega, link30.omega, link31.omega, link32.omega]
      target: 0
      weight: beta
# Control: a cubic spline on 20 intervals (N + 3 = 23 coefficients per torque), integrated
# straight across its nodes (C2 there: no restart, no re-projection of the adjoint;
# checkpoint_steps 5000 keeps the horizon in one checkpoint interval). Against the
# piecewise-linear control on 50 intervals with a restart at every node it solves 1.5-2.5x
# faster with fewer coefficients and reaches the same J or a lower one (docs/benchmarks.md §4,
# §5). rtol 1e-10, not 1e-9: without restarts J is noisier in c, and at 1e-9 the line search of
# CH-16 stopped at that noise (NO_PROGRESS) before the tolerance.
# Solver: plain L-BFGS. The Gauss-Newton model that the shorter chains use
# (gauss_newton_interval 3) costs 2N backward solves per rebuild and gets less far in the same
# time here. Neither converges within the time limit (bench/results/catalogue-solves.md): from
# u = 0 the long chains need many short steps (the Hessian is indefinite there, and a
# Gauss-Newton step holds for a tenth of its length). Why: the reaction cost holds a term
# w g sum_k M_k^2 v_c,y(tf) of the end state (M_k the mass below joint k), which makes the
# end-state cost indefinite at the target from CH-32 on (least eigenvalue 27 on CH-16, -460 on
# CH-32, -4286 on CH-64); with w scaled down until it is definite, both converge
# (docs/benchmarks.md §6).
# gradient_tolerance 1e-5 on the relative stationarity norm s, not 1e-6: the gradient's
# noise floor (measured at rtol 1e-9) is near 1e-5 on the long chains. J - J* ~ (s |J|)^2 / (2 mu),
# mu >= 1 (the u^2 weight), so the relative error is at most s^2 |J| / 2 = 5e-11 |J|: 4e-8 on
# CH-16 (J = 839), below 3e-7 on CH-32 and 2e-6 on CH-64 (J < J(u = 0) = 5594, 41697). The
# bound is loose: on CH-8, J at s = 1.4e-5 is within 2e-9 of J at s = 4.7e-7.
solver:
  method: lbfgs
  max_iterations: 5000
  max_evaluations: 12000
  gradient_tolerance: 1e-5
  integrator: {formulation: ggl, rtol: 1e-10, atol: 1e-12, restart_at_continuous_nodes: false,
               checkpoint_steps: 5000}
reference: {model: chain}
