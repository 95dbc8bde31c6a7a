scenario: scenario.yaml
set: {taxis.algorithm: spsa, taxis.iterations: 6}
runs: 2
axes:
  - zip:
      - {key: taxis.gains.a, values: [2, 4, 6]}
      - {key: taxis.gains.h, values: [0.5, 0.75, 1.0]}
