# Rooms bench (issue 25): two 6 m x 6 m rooms side by side, joined by a 1.5 m door (y 1-2.5 m) in the
# plasterboard partition at x = 6 m (5 dB, blocking); the robot starts in the west room, the node is
# in the east room.
seed: 64
world:
  dimensions: 2
  bounds: {min: [-0.5, -0.5], max: [12.5, 6.5]}
  walls:
    - {from: [0, 0], to: [12, 0], loss_db: 8}
    - {from: [12, 0], to: [12, 6], loss_db: 8}
    - {from: [12, 6], to: [0, 6], loss_db: 8}
    - {from: [0, 6], to: [0, 0], loss_db: 8}
    - {from: [6, 0], to: [6, 1], loss_db: 5}       # the partition, door at y 1-2.5 m
    - {from: [6, 2.5], to: [6, 6], loss_db: 5}
radio:
  frequency_hz: 2.4e9
  path_loss: {model: log_distance, exponent: 3.0, reference_distance_m: 1.0, reference_loss_db: 40.0}
  shadowing: {sigma_db: 2.0, correlation_m: 5.0, min_scale_m: 5.0}
  fading: {model: multipath, paths: 24, rician_k: 0.0}
  noise_sigma_db: 2.0
  quantization_db: 1.0
  sensitivity_dbm: -95.0
  packet_rate_hz: 30.0
  packet_loss: 0.05
nodes:
  - {name: target, position: [10, 4], tx_power_dbm: 20.0}
robot: {platform: ground, start: [2, 4], speed_mps: 0.5, motor_noise: 0.02, radius_m: 0.2}
taxis:
  algorithm: fdsa
  estimator: linear_fit
  gains: {a: 4.0, A: 10, alpha: 0.602, h: 0.75, gamma: 0.101}
  max_step_m: 1.0
  iterations: 100
  packets_per_probe: 10
objective: {seek: target}
success_radius_m: 1.0
