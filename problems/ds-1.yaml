# DS-1: four-bar path generator (Sohoni & Haug 1981, example 1; results in
# docs/mechanism-design.md §5). Minimise the largest deviation b9 of the coupler point
# P from the line y = 0 over 19 grid points of the crank angle (+-20 degrees), subject to P's
# travel along the line, the crank conditions and bounds. Links: x axis along the link, centre of
# mass at the middle (unit masses: the problem is kinematic). Run: dmoc design problems/ds-1.yaml
design:
  name: ds-1
  description: four-bar path generator, min-max deviation from a straight line
  variables:
    b1: {start: 3, lower: 1}          # crank length
    b2: {start: 12, lower: 0.001}     # coupler length
    b3: {start: 12, lower: 0.001}     # rocker length
    b4: {start: 0}                    # direction of the base line O2 -> O4
    b5: {start: 0}                    # crank angle offset
    b6: {start: -16.18}               # height of O2
    b7: {start: 5, lower: 0, upper: 20}   # coupler point: distance from B
    b8: {start: 0.5, lower: 0}        # coupler point: angle to the coupler
    b9: {start: 0.7}                  # bound on the deviation (the cost)
  parameters:
    base: 10
  bodies:
    # guess: the start design's assembly at the first grid point (B above the base line).
    crank:   {mass: 1, inertia: 1, guess: [1.409539, -16.693030, -0.349066]}
    coupler: {mass: 1, inertia: 1, guess: [3.805300, -11.287668, 1.405677]}
    rocker:  {mass: 1, inertia: 1, guess: [7.395761, -10.774638, 2.019769]}
  joints:
    O2: {body_i: crank, point_i: [-b1/2, 0], body_j: ground, point_j: [0, b6]}
    A:  {body_i: crank, point_i: [b1/2, 0], body_j: coupler, point_j: [-b2/2, 0]}
    B:  {body_i: coupler, point_i: [b2/2, 0], body_j: rocker, point_j: [b3/2, 0]}
    O4: {body_i: rocker, point_i: [-b3/2, 0], body_j: ground,
         point_j: [base*cos(b4), b6 + base*sin(b4)]}
  drivers:
    crank: {body_i: crank, body_j: ground, offset: b4 + b5, rate: 1}   # theta2 = b4 + b5 + alpha
  points:
    P: {body: coupler, at: [b2/2 + b7*cos(b8), b7*sin(b8)]}
  input: {from: -0.3490658503988659, to: 0.3490658503988659, points: 19}
  cost: {design: b9}
  constraints:
    deviation_above: {grid: P.y - b9}
    deviation_below: {grid: -P.y - b9}
    travel: {sum: P.x, weights: {first: -1, last: 1}, value: 4 - I}
    crank_long_coupler: {design: b2 - b3 + b1 - 10}
    crank_long_rocker: {design: b3 - b2 + b1 - 10}
    crank_short: {design: b1 + 10 - b2 - b3}
  plot: {wanted_path: [[2, 0], [11, 0]]}   # the line y = 0 that P should follow
