set:
  taxis.algorithm: continuous
runs: 30
seed: 1
axes:
  - zip:
      - {key: taxis.continuous.weave_amplitude_m, values: [0.3, 0.3, 0.2, 0.1, 0.2, 0.4, 0.6]}
      - {key: taxis.continuous.weave_period_m, values: [1.5, 3, 3, 6, 6, 6, 6]}
