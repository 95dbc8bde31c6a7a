# Bench: office, as examples/office.yaml. A 30 m x 20 m floor with plasterboard and concrete walls,
# correlated shadowing and strong multipath (Rayleigh, 24 plane waves at 2.4 GHz); a ground robot,
# which sees fading as a fixed bias.
seed: 21
world:
  dimensions: 2
  bounds: {min: [0, 0], max: [30, 20]}
  walls:
    # Every wall blocks the robot (blocks_robot: true by default); the gaps are doors: x = 10 m
    # at y 8-12 m, x = 20 m above y = 14 m, and the open ends of the glass and the east wall.
    - {from: [10, 0], to: [10, 8], loss_db: 5}     # plasterboard
    - {from: [10, 12], to: [10, 20], loss_db: 5}
    - {from: [20, 0], to: [20, 14], loss_db: 8}    # concrete
    - {from: [0, 10], to: [6, 10], loss_db: 3}     # glass
    - {from: [24, 8], to: [30, 8], loss_db: 5}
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
  - {name: target, position: [25, 15], tx_power_dbm: 20.0}
robot: {platform: ground, start: [12, 5], speed_mps: 0.5, motor_noise: 0.02, radius_m: 0.2}
taxis:
  algorithm: fdsa
  estimator: linear_fit
  gains: {a: 4.0, A: 10, alpha: 0.602, h: 0.75, gamma: 0.101}
  max_step_m: 1.0
  iterations: 100
  packets_per_probe: 10
objective: {seek: target}
success_radius_m: 1.0
