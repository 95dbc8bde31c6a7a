# The Kolakowski flat's synthetic twin: bench/flat/anchorK.yaml (same map, nodes, robot, taxis,
# fading and noise) with the radio model `rftaxis calibrate` fitted to the flat's survey instead of
# the measured field (docs/calibrate.md): the pooled log-distance law with an elevation pattern per
# anchor (one exponent, P0 per anchor as tx_power_dbm - reference_loss_db, each anchor at its height
# above the tag with its fitted cos^q antenna: the strongest readings lie on a ring around it, as in
# the survey) and the pooled semivariogram's Gudmundson shadowing, drawn anew in every episode.
# The survey's data are CC BY 4.0 (examples/surveys/README.md).
# Seek another anchor with --set objective.seek=anchor3.
seed: 41
world:
  dimensions: 2
  bounds: {min: [-0.5, -0.5], max: [9.6, 7.6]}
  map: maps/kolakowski_flat.yaml
  map_loss_db: 0
radio:
  frequency_hz: 2.44e9
  path_loss:
    model: log_distance
    exponent: 2.7432           # pooled law with an elevation pattern per node (plain law: 2.15 [1.42, 2.97])
    reference_distance_m: 1
    reference_loss_db: 40.1956  # Friis at 1 m, 2.44 GHz
    near_field: continued
    min_distance_m: 0.1         # the fit's d_min; the anchors' heights above the tag are explicit
  shadowing: {sigma_db: 6.836, correlation_m: 3.42, min_scale_m: 0}  # pooled semivariogram
  fading: {model: multipath, paths: 24, rician_k: 3}  # as bench/flat: synthetic small scale
  noise_sigma_db: 2.0
  quantization_db: 1.0
  sensitivity_dbm: -100.0
  packet_rate_hz: 15.0
nodes:  # height_m: above the tag (1.3 m); antenna: the fitted elevation pattern cos^q (docs/models.md, "Antenna")
  - {name: anchor1, position: [5.48, 2.41], tx_power_dbm: -3.961, height_m: 0.78, antenna: {elevation_exponent: 7.564}}
  - {name: anchor2, position: [0.79, 6.75], tx_power_dbm: -3.096, height_m: 1.32, antenna: {elevation_exponent: 1.083}}
  - {name: anchor3, position: [3.03, 0.14], tx_power_dbm: -0.758, height_m: 1.08, antenna: {elevation_exponent: 2.387}}
  - {name: anchor4, position: [3.79, 7.06], tx_power_dbm: 0.447, height_m: 0.55, antenna: {elevation_exponent: 6.417}}
  - {name: anchor5, position: [5.99, 0.43], tx_power_dbm: -4.115, height_m: 1.01, antenna: {elevation_exponent: 0}}
  - {name: anchor6, position: [8.66, 6.59], tx_power_dbm: 1.803, height_m: 1.11, antenna: {elevation_exponent: 5.401}}
robot: {platform: ground, start: [4.5, 4.0], speed_mps: 0.3, motor_noise: 0.02, radius_m: 0.2}
taxis:
  algorithm: fdsa
  estimator: linear_fit
  gains: {a: 1.0, A: 10, alpha: 0.602, h: 0.3, gamma: 0.101}
  max_step_m: 0.5
  iterations: 80
  packets_per_probe: 10
objective: {seek: anchor1}
success_radius_m: 1.0
