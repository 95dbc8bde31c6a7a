runs: 3
axes:
  - key: radio.noise_sigma_db
    range: {from: 0.5, to: 4, step: 0.5}
  - key: taxis.algorithm
    values: [fdsa, spsa, rdsa, chemotaxis, continuous]
