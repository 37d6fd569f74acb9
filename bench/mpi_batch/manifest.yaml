# 40 solves of MP-3b (the two-link arm) on a 10-interval control grid: five and four masses of
# the two links, two terminal weights; one to two seconds of CPU each. On this coarse grid 24 of
# them stop with NO_PROGRESS (not_converged, a result): the same in every run and mode.
defaults:
  set: {control.intervals: 10}
jobs:
  - file: problems/mp-3b.yaml
    grid:
      parameters.m1: [0.8, 1.0, 1.2, 1.4, 1.6]
      parameters.m2: [0.8, 1.0, 1.2, 1.4]
      parameters.alpha: [100, 200]
