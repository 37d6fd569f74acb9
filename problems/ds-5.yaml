# DS-5: dynamic balancing of a four-bar by one counterweight (Sohoni & Haug 1981, example 5; results
# in docs/mechanism-design.md §5). A point mass b1 on the rocker at (-b2, b3) of the
# rocker's frame (origin O4, x axis to B); minimise the RMS shaking force -(F1 + F4) over one
# revolution at constant crank speed with the RMS bearing forces at joints 1 and 4 at most 1.25
# times those of the unbalanced mechanism (reference_design). Horizontal: no gravity. The periodic
# trapezoid rule on 72 points. Run: dmoc design problems/ds-5.yaml
design:
  name: ds-5
  description: four-bar shaking-force balancing by a rocker counterweight
  variables:
    b1: {start: 0.30, lower: 0, upper: 2, scale: 1}         # counterweight mass [kg]
    b2: {start: 0, lower: -0.1, upper: 0.1, scale: 0.001}   # behind the pivot [m]
    b3: {start: 0, lower: -0.1, upper: 0.1, scale: 0.001}   # across the rocker [m]
  parameters:
    l1: 0.0254
    l2: 0.1016
    l3: 0.0762
    m1: 0.04588
    m2: 0.1084
    m3: 0.06602
    mass: m3 + b1                       # rocker with the counterweight
    cx: (m3*l3/2 - b1*b2) / mass        # its centre of mass in the rocker frame
    cy: b1*b3 / mass
    inertia: 6.779e-5 + m3*((l3/2 - cx)^2 + cy^2) + b1*((b2 + cx)^2 + (b3 - cy)^2)
  bodies:
    crank:   {mass: m1, inertia: m1*l1^2/3, guess: [0, 0, 0]}   # centre of mass on O2
    coupler: {mass: m2, inertia: 3.208e-4, guess: [0.060325, 0.036890, 0.812756]}
    rocker:  {mass: mass, inertia: inertia, guess: [0.0762 + cx*cos(1.318116) - cy*sin(1.318116),
                                                    cx*sin(1.318116) + cy*cos(1.318116), 1.318116]}
  joints:
    O2: {body_i: crank, point_i: [0, 0], body_j: ground, point_j: [0, 0]}
    A:  {body_i: crank, point_i: [l1, 0], body_j: coupler, point_j: [-l2/2, 0]}
    B:  {body_i: coupler, point_i: [l2/2, 0], body_j: rocker, point_j: [l3 - cx, -cy]}
    O4: {body_i: rocker, point_i: [-cx, -cy], body_j: ground, point_j: [0.0762, 0]}
  drivers:
    crank: {body_i: crank, body_j: ground, rate: 1}   # theta2 = alpha
  gravity: [0, 0]
  input: {from: 0, to: 2*pi, points: 72, periodic: true, rate: 10*pi}
  reference_design: {b1: 0, b2: 0, b3: 0}
  cost: {integral: (O2.fx + O4.fx)^2 + (O2.fy + O4.fy)^2, value: sqrt(I/range)}
  constraints:
    bearing1_rms: {integral: O2.fx^2 + O2.fy^2, value: sqrt(I/range) - 1.25*sqrt(I_ref/range)}
    bearing4_rms: {integral: O4.fx^2 + O4.fy^2, value: sqrt(I/range) - 1.25*sqrt(I_ref/range)}
  plot: {units: si}
