set:
  taxis.algorithm: continuous
runs: 30
seed: 1
axes:
  - key: taxis.continuous.window_m
    values: [3, 5, 6, 7, 8]
