# A small sweep for the tests (tests/apps/sweep_test.sh, sweep_mpi_test.sh): 2 x 2 points of
# 6 short episodes. chemotaxis and fdsa differ several-fold in episode length.
scenario: ../../../examples/open_space.yaml
set:
  taxis.iterations: 80
runs: 6
seed: 7
axes:
  - key: taxis.algorithm
    values: [fdsa, chemotaxis]
  - key: radio.noise_sigma_db
    range: {from: 1, to: 3, step: 2}
