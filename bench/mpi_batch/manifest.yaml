# 40 solves of PD-2b as shipped (100 intervals, cubic spline): five target angles, four
# horizons, two masses; each a fraction of a second to about one second.
jobs:
  - file: problems/pd-2b.yaml
    grid:
      parameters.theta_d: [-1.2, -1.4, -1.57, -1.7, -1.9]
      horizon.tf: [0.8, 1.0, 1.2, 1.4]
      parameters.m: [5, 10]
