# The Kolakowski flat as a ROS map_server map (scripts/make_flat_map.py; see README.md here).
image: kolakowski_flat.pgm
resolution: 0.05
origin: [-0.5, -0.5, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
mode: trinary
