scenario: scenario.yaml
set:
  taxis.iterations: 80
runs: 6
seed: 7
axes:
  - key: taxis.algorithm
    values: [fdsa, chemotaxis]
  - key: radio.noise_sigma_db
    range: {from: 1, to: 3, step: 2}
