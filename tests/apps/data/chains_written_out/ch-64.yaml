# CH-64: chain of 64 uniform links hanging from a ground pin, an absolute torque on every link
# (scaling benchmark, docs/catalogue.md §5). joint1 holds link1 to the ground (joint1.fx/fy: force
# of the ground on link1); joint<k> joins link<k-1> to link<k> (force of link<k> on link<k-1>).
# Generated: the same pattern for every N.
name: ch-64
description: "Pendulum chain of 64 links, cost sum u^2 + 0.01 sum |joint forces|^2, links to -pi/2 at rest"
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
  link33: {mass: m, inertia: m*l^2/3, angle: theta0, position: [65*l*cos(theta0), 65*l*sin(theta0)]}
  link34: {mass: m, inertia: m*l^2/3, angle: theta0, position: [67*l*cos(theta0), 67*l*sin(theta0)]}
  link35: {mass: m, inertia: m*l^2/3, angle: theta0, position: [69*l*cos(theta0), 69*l*sin(theta0)]}
  link36: {mass: m, inertia: m*l^2/3, angle: theta0, position: [71*l*cos(theta0), 71*l*sin(theta0)]}
  link37: {mass: m, inertia: m*l^2/3, angle: theta0, position: [73*l*cos(theta0), 73*l*sin(theta0)]}
  link38: {mass: m, inertia: m*l^2/3, angle: theta0, position: [75*l*cos(theta0), 75*l*sin(theta0)]}
  link39: {mass: m, inertia: m*l^2/3, angle: theta0, position: [77*l*cos(theta0), 77*l*sin(theta0)]}
  link40: {mass: m, inertia: m*l^2/3, angle: theta0, position: [79*l*cos(theta0), 79*l*sin(theta0)]}
  link41: {mass: m, inertia: m*l^2/3, angle: theta0, position: [81*l*cos(theta0), 81*l*sin(theta0)]}
  link42: {mass: m, inertia: m*l^2/3, angle: theta0, position: [83*l*cos(theta0), 83*l*sin(theta0)]}
  link43: {mass: m, inertia: m*l^2/3, angle: theta0, position: [85*l*cos(theta0), 85*l*sin(theta0)]}
  link44: {mass: m, inertia: m*l^2/3, angle: theta0, position: [87*l*cos(theta0), 87*l*sin(theta0)]}
  link45: {mass: m, inertia: m*l^2/3, angle: theta0, position: [89*l*cos(theta0), 89*l*sin(theta0)]}
  link46: {mass: m, inertia: m*l^2/3, angle: theta0, position: [91*l*cos(theta0), 91*l*sin(theta0)]}
  link47: {mass: m, inertia: m*l^2/3, angle: theta0, position: [93*l*cos(theta0), 93*l*sin(theta0)]}
  link48: {mass: m, inertia: m*l^2/3, angle: theta0, position: [95*l*cos(theta0), 95*l*sin(theta0)]}
  link49: {mass: m, inertia: m*l^2/3, angle: theta0, position: [97*l*cos(theta0), 97*l*sin(theta0)]}
  link50: {mass: m, inertia: m*l^2/3, angle: theta0, position: [99*l*cos(theta0), 99*l*sin(theta0)]}
  link51: {mass: m, inertia: m*l^2/3, angle: theta0, position: [101*l*cos(theta0), 101*l*sin(theta0)]}
  link52: {mass: m, inertia: m*l^2/3, angle: theta0, position: [103*l*cos(theta0), 103*l*sin(theta0)]}
  link53: {mass: m, inertia: m*l^2/3, angle: theta0, position: [105*l*cos(theta0), 105*l*sin(theta0)]}
  link54: {mass: m, inertia: m*l^2/3, angle: theta0, position: [107*l*cos(theta0), 107*l*sin(theta0)]}
  link55: {mass: m, inertia: m*l^2/3, angle: theta0, position: [109*l*cos(theta0), 109*l*sin(theta0)]}
  link56: {mass: m, inertia: m*l^2/3, angle: theta0, position: [111*l*cos(theta0), 111*l*sin(theta0)]}
  link57: {mass: m, inertia: m*l^2/3, angle: theta0, position: [113*l*cos(theta0), 113*l*sin(theta0)]}
  link58: {mass: m, inertia: m*l^2/3, angle: theta0, position: [115*l*cos(theta0), 115*l*sin(theta0)]}
  link59: {mass: m, inertia: m*l^2/3, angle: theta0, position: [117*l*cos(theta0), 117*l*sin(theta0)]}
  link60: {mass: m, inertia: m*l^2/3, angle: theta0, position: [119*l*cos(theta0), 119*l*sin(theta0)]}
  link61: {mass: m, inertia: m*l^2/3, angle: theta0, position: [121*l*cos(theta0), 121*l*sin(theta0)]}
  link62: {mass: m, inertia: m*l^2/3, angle: theta0, position: [123*l*cos(theta0), 123*l*sin(theta0)]}
  link63: {mass: m, inertia: m*l^2/3, angle: theta0, position: [125*l*cos(theta0), 125*l*sin(theta0)]}
  link64: {mass: m, inertia: m*l^2/3, angle: theta0, position: [127*l*cos(theta0), 127*l*sin(theta0)]}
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
  joint33: {type: revolute, body: link32, point: [l, 0], other: link33, other_point: [-l, 0]}
  joint34: {type: revolute, body: link33, point: [l, 0], other: link34, other_point: [-l, 0]}
  joint35: {type: revolute, body: link34, point: [l, 0], other: link35, other_point: [-l, 0]}
  joint36: {type: revolute, body: link35, point: [l, 0], other: link36, other_point: [-l, 0]}
  joint37: {type: revolute, body: link36, point: [l, 0], other: link37, other_point: [-l, 0]}
  joint38: {type: revolute, body: link37, point: [l, 0], other: link38, other_point: [-l, 0]}
  joint39: {type: revolute, body: link38, point: [l, 0], other: link39, other_point: [-l, 0]}
  joint40: {type: revolute, body: link39, point: [l, 0], other: link40, other_point: [-l, 0]}
  joint41: {type: revolute, body: link40, point: [l, 0], other: link41, other_point: [-l, 0]}
  joint42: {type: revolute, body: link41, point: [l, 0], other: link42, other_point: [-l, 0]}
  joint43: {type: revolute, body: link42, point: [l, 0], other: link43, other_point: [-l, 0]}
  joint44: {type: revolute, body: link43, point: [l, 0], other: link44, other_point: [-l, 0]}
  joint45: {type: revolute, body: link44, point: [l, 0], other: link45, other_point: [-l, 0]}
  joint46: {type: revolute, body: link45, point: [l, 0], other: link46, other_point: [-l, 0]}
  joint47: {type: revolute, body: link46, point: [l, 0], other: link47, other_point: [-l, 0]}
  joint48: {type: revolute, body: link47, point: [l, 0], other: link48, other_point: [-l, 0]}
  joint49: {type: revolute, body: link48, point: [l, 0], other: link49, other_point: [-l, 0]}
  joint50: {type: revolute, body: link49, point: [l, 0], other: link50, other_point: [-l, 0]}
  joint51: {type: revolute, body: link50, point: [l, 0], other: link51, other_point: [-l, 0]}
  joint52: {type: revolute, body: link51, point: [l, 0], other: link52, other_point: [-l, 0]}
  joint53: {type: revolute, body: link52, point: [l, 0], other: link53, other_point: [-l, 0]}
  joint54: {type: revolute, body: link53, point: [l, 0], other: link54, other_point: [-l, 0]}
  joint55: {type: revolute, body: link54, point: [l, 0], other: link55, other_point: [-l, 0]}
  joint56: {type: revolute, body: link55, point: [l, 0], other: link56, other_point: [-l, 0]}
  joint57: {type: revolute, body: link56, point: [l, 0], other: link57, other_point: [-l, 0]}
  joint58: {type: revolute, body: link57, point: [l, 0], other: link58, other_point: [-l, 0]}
  joint59: {type: revolute, body: link58, point: [l, 0], other: link59, other_point: [-l, 0]}
  joint60: {type: revolute, body: link59, point: [l, 0], other: link60, other_point: [-l, 0]}
  joint61: {type: revolute, body: link60, point: [l, 0], other: link61, other_point: [-l, 0]}
  joint62: {type: revolute, body: link61, point: [l, 0], other: link62, other_point: [-l, 0]}
  joint63: {type: revolute, body: link62, point: [l, 0], other: link63, other_point: [-l, 0]}
  joint64: {type: revolute, body: link63, point: [l, 0], other: link64, other_point: [-l, 0]}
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
  u33: {type: torque, body: link33}
  u34: {type: torque, body: link34}
  u35: {type: torque, body: link35}
  u36: {type: torque, body: link36}
  u37: {type: torque, body: link37}
  u38: {type: torque, body: link38}
  u39: {type: torque, body: link39}
  u40: {type: torque, body: link40}
  u41: {type: torque, body: link41}
  u42: {type: torque, body: link42}
  u43: {type: torque, body: link43}
  u44: {type: torque, body: link44}
  u45: {type: torque, body: link45}
  u46: {type: torque, body: link46}
  u47: {type: torque, body: link47}
  u48: {type: torque, body: link48}
  u49: {type: torque, body: link49}
  u50: {type: torque, body: link50}
  u51: {type: torque, body: link51}
  u52: {type: torque, body: link52}
  u53: {type: torque, body: link53}
  u54: {type: torque, body: link54}
  u55: {type: torque, body: link55}
  u56: {type: torque, body: link56}
  u57: {type: torque, body: link57}
  u58: {type: torque, body: link58}
  u59: {type: torque, body: link59}
  u60: {type: torque, body: link60}
  u61: {type: torque, body: link61}
  u62: {type: torque, body: link62}
  u63: {type: torque, body: link63}
  u64: {type: torque, body: link64}
initial_state:
  hold: [link1.theta, link2.theta, link3.theta, link4.theta, link5.theta, link6.theta, link7.theta, link8.theta, link9.theta, link10.theta, link11.theta, link12.theta, link13.theta, link14.theta, link15.theta, link16.theta, link17.theta, link18.theta, link19.theta, link20.theta, link21.theta, link22.theta, link23.theta, link24.theta, link25.theta, link26.theta, link27.theta, link28.theta, link29.theta, link30.theta, link31.theta, link32.theta, link33.theta, link34.theta, link35.theta, link36.theta, link37.theta, link38.theta, link39.theta, link40.theta, link41.theta, link42.theta, link43.theta, link44.theta, link45.theta, link46.theta, link47.theta, link48.theta, link49.theta, link50.theta, link51.theta, link52.theta, link53.theta, link54.theta, link55.theta, link56.theta, link57.theta, link58.theta, link59.theta, link60.theta, link61.theta, link62.theta, link63.theta, link64.theta,
         link1.omega, link2.omega, link3.omega, link4.omega, link5.omega, link6.omega, link7.omega, link8.omega, link9.omega, link10.omega, link11.omega, link12.omega, link13.omega, link14.omega, link15.omega, link16.omega, link17.omega, link18.omega, link19.omega, link20.omega, link21.omega, link22.omega, link23.omega, link24.omega, link25.omega, link26.omega, link27.omega, link28.omega, link29.omega, link30.omega, link31.omega, link32.omega, link33.omega, link34.omega, link35.omega, link36.omega, link37.omega, link38.omega, link39.omega, link40.omega, link41.omega, link42.omega, link43.omega, link44.omega, link45.omega, link46.omega, link47.omega, link48.omega, link49.omega, link50.omega, link51.omega, link52.omega, link53.omega, link54.omega, link55.omega, link56.omega, link57.omega, link58.omega, link59.omega, link60.omega, link61.omega, link62.omega, link63.omega, link64.omega]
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
      coordinates: [link1.theta, link2.theta, link3.theta, link4.theta, link5.theta, link6.theta, link7.theta, link8.theta, link9.theta, link10.theta, link11.theta, link12.theta, link13.theta, link14.theta, link15.theta, link16.theta, link17.theta, link18.theta, link19.theta, link20.theta, link21.theta, link22.theta, link23.theta, link24.theta, link25.theta, link26.theta, link27.theta, link28.theta, link29.theta, link30.theta, link31.theta, link32.theta, link33.theta, link34.theta, link35.theta, link36.theta, link37.theta, link38.theta, link39.theta, link40.theta, link41.theta, link42.theta, link43.theta, link44.theta, link45.theta, link46.theta, link47.theta, link48.theta, link49.theta, link50.theta, link51.theta, link52.theta, link53.theta, link54.theta, link55.theta, link56.theta, link57.theta, link58.theta, link59.theta, link60.theta, link61.theta, link62.theta, link63.theta, link64.theta]
      target: theta_d
      weight: alpha
    - type: velocity
      velocities: [link1.omega, link2.omega, link3.omega, link4.omega, link5.omega, link6.omega, link7.omega, link8.omega, link9.omega, link10.omega, link11.omega, link12.omega, link13.omega, link14.omega, link15.omega, link16.omega, link17.omega, link18.omega, link19.omega, link20.omega, link21.omega, link22.omega, link23.omega, link24.omega, link25.omega, link26.omega, link27.omega, link28.omega, link29.omega, link30.omega, link31.omega, link32.omega, link33.omega, link34.omega, link35.omega, link36.omega, link37.omega, link38.omega, link39.omega, link40.omega, link41.omega, link42.omega, link43.omega, link44.omega, link45.omega, link46.omega, link47.omega, link48.omega, link49.omega, link50.omega, link51.omega, link52.omega, link53.omega, link54.omega, link55.omega, link56.omega, link57.omega, link58.omega, link59.omega, link60.omega, link61.omega, link62.omega, link63.omega, link64.omega]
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
