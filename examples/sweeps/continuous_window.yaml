# Continuous taxis: the window length W against success and reach ratio (docs/continuous.md,
# "The window length"), on the built-in default scenario (the office plus a relay node).
#   rftaxis sweep examples/sweeps/continuous_window.yaml --out out/window --threads 2
# No `scenario:` key: the built-in default. Weave at its default 0.2 m / 6 m.
set:
  taxis.algorithm: continuous
runs: 30
seed: 1
axes:
  - key: taxis.continuous.window_m
    values: [3, 5, 6, 7, 8]
