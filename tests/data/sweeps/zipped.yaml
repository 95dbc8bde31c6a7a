# Zipped axes: (amplitude, period) pairs advance together; 3 points x 2 runs.
scenario: ../../../examples/open_space.yaml
set: {taxis.algorithm: spsa, taxis.iterations: 6}
runs: 2
axes:
  - zip:
      - {key: taxis.gains.a, values: [2, 4, 6]}
      - {key: taxis.gains.h, values: [0.5, 0.75, 1.0]}
