# The ROS example and end-to-end test (apps/ros, docs/ros.md): a 24 m x 18 m office whose walls
# attenuate the radio but leave the robot a clear floor (only the outer bounds stop it), one node
# to seek, and a ground robot at 1 m/s driven by continuous taxis, which steers a velocity-controlled
# base without stopping. rftaxis_fake_robot simulates episode ~episode of this file; rftaxis_ros
# reads its taxis, objective, robot and radio sections. `rftaxis simulate --scenario
# examples/ros/office.yaml` runs the same worlds without ROS.
seed: 14
world:
  dimensions: 2
  bounds: {min: [0, 0], max: [24, 18]}
  walls:
    - {from: [12, 0], to: [12, 8], loss_db: 5, blocks_robot: false}    # plasterboard with doorways
    - {from: [12, 11], to: [12, 18], loss_db: 5, blocks_robot: false}
    - {from: [0, 9], to: [6, 9], loss_db: 3, blocks_robot: false}      # glass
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
  - {name: target, position: [16, 12], tx_power_dbm: 20.0}
robot: {platform: ground, start: [7, 6], speed_mps: 1.0, motor_noise: 0.02, radius_m: 0.2}
taxis:
  algorithm: continuous
  time_budget_s: 600      # the simulator needs 95-270 s on episodes 0-9; bounds a slow ROS run
objective: {seek: target}
success_radius_m: 1.0
