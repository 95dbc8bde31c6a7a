# Bench, the measured flat: the Kolakowski furnished flat (examples/maps, examples/surveys; CC BY 4.0,
# see their READMEs), the robot seeking anchor2 through the measured field of radio.survey: per anchor
# the calibrated log-distance law plus the kriged residual of the 4104-position robot survey
# (docs/calibrate.md). Synthetic on top: small-scale fading (the survey does not resolve lambda/2),
# per-packet noise, 1 dB reporting. Rician K = 3 plus 2 dB of noise give about the survey's nugget
# (3.3-4.5 dB: small-scale + measurement). The walls block the robot (world.map); their radio loss
# is in the measured field already (map_loss_db 0). A ground robot at the tag's height (1.3 m) starts in the
# living room.
seed: 42
world:
  dimensions: 2
  bounds: {min: [-0.5, -0.5], max: [9.6, 7.6]}
  map: ../../examples/maps/kolakowski_flat.yaml
  map_loss_db: 0
radio:
  frequency_hz: 2.44e9
  survey:
    file: ../../examples/surveys/kolakowski_flat_survey.csv
    nodes: ../../examples/surveys/kolakowski_flat_anchors.csv
  fading: {model: multipath, paths: 24, rician_k: 3}
  noise_sigma_db: 2.0
  quantization_db: 1.0
  sensitivity_dbm: -100.0
  packet_rate_hz: 15.0
nodes:
  - {name: anchor1, position: [5.48, 2.41], tx_power_dbm: 0}
  - {name: anchor2, position: [0.79, 6.75], tx_power_dbm: 0}
  - {name: anchor3, position: [3.03, 0.14], tx_power_dbm: 0}
  - {name: anchor4, position: [3.79, 7.06], tx_power_dbm: 0}
  - {name: anchor5, position: [5.99, 0.43], tx_power_dbm: 0}
  - {name: anchor6, position: [8.66, 6.59], tx_power_dbm: 0}
robot: {platform: ground, start: [4.5, 4.0], speed_mps: 0.3, motor_noise: 0.02, radius_m: 0.2}
taxis:
  algorithm: fdsa
  estimator: linear_fit
  gains: {a: 1.0, A: 10, alpha: 0.602, h: 0.3, gamma: 0.101}
  max_step_m: 0.5
  iterations: 80
  packets_per_probe: 10
objective: {seek: anchor2}
success_radius_m: 1.0
