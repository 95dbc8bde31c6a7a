# Rooms bench (issue 25): a 12 m x 8 m room bounded by its concrete walls (8 dB, blocking), node on the north wall: 3 cm inside it, behind its face (its 8 dB on every path from the room).
# Radio as bench office_ground (2 dB / 5 m shadowing, Rayleigh multipath, 2 dB noise, 1 dB readings).
# The bounds leave 0.5 m outside the walls, so that a node inside a wall lies in the world; the walls
# stop the robot.
seed: 55
world:
  dimensions: 2
  bounds: {min: [-0.5, -0.5], max: [12.5, 8.5]}
  walls:
    - {from: [0, 0], to: [12, 0], loss_db: 8}
    - {from: [12, 0], to: [12, 8], loss_db: 8}
    - {from: [12, 8], to: [0, 8], loss_db: 8}
    - {from: [0, 8], to: [0, 0], loss_db: 8}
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
  - {name: target, position: [9, 8.03], tx_power_dbm: 20.0}
robot: {platform: ground, start: [1, 1], speed_mps: 0.5, motor_noise: 0.02, radius_m: 0.2}
taxis:
  algorithm: fdsa
  estimator: linear_fit
  gains: {a: 4.0, A: 10, alpha: 0.602, h: 0.75, gamma: 0.101}
  max_step_m: 1.0
  iterations: 100
  packets_per_probe: 10
objective: {seek: target}
success_radius_m: 1.0
