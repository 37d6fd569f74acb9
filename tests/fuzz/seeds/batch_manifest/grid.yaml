defaults: {command: solve, set: {solver.max_iterations: 50}}
jobs:
  - problems/pd-2b.yaml
  - {file: problems/pd-2b.yaml, set: {parameters.m: 5}}
  - file: problems/sm-1a.yaml
    command: simulate
    set: [horizon.tf=2]
    grid: {parameters.m1: [1, 2, 3], horizon.tf: [0.5, 1]}
