# The Kolakowski furnished flat (9 x 7 m; examples/maps/README.md, CC BY 4.0): a ROS map_server
# floor plan whose walls block the robot and attenuate the radio. A small ground robot starts in the
# hall and seeks BLE anchor 6 (dataset frame; anchors.csv) in the east room, two doors away. The
# radio is the project's synthetic model on that floor plan (a measured field: issue 13).
seed: 61
world:
  dimensions: 2
  bounds: {min: [-0.5, -0.5], max: [9.6, 7.6]}   # the map's extent
  map: maps/kolakowski_flat.yaml
  map_loss_db: 5.0      # per wall the ray crosses (a run of occupied cells)
radio:
  frequency_hz: 2.4e9
  path_loss: {model: log_distance, exponent: 2.5, reference_distance_m: 1.0, reference_loss_db: 40.0}
  shadowing: {sigma_db: 2.0, correlation_m: 2.0, min_scale_m: 2.0}
  fading: {model: multipath, paths: 24, rician_k: 1.0}
  noise_sigma_db: 2.0
  quantization_db: 1.0
  sensitivity_dbm: -100.0
  packet_rate_hz: 30.0
  packet_loss: 0.05
nodes:
  - {name: anchor6, position: [8.66, 6.59], tx_power_dbm: 0.0}
robot: {platform: ground, start: [1.0, 1.0], speed_mps: 0.3, motor_noise: 0.02, radius_m: 0.15}
taxis:
  algorithm: continuous
  continuous: {window_m: 3.0, weave_amplitude_m: 0.15, weave_period_m: 3.0, escape_m: 3.0}
objective: {seek: anchor6}
success_radius_m: 0.5
