# Straight tunnel of the paper: 6 m long, 0.6 m square inner section, 0.05 m walls.
# The axis runs at z = 0.50 m so the floor is 0.20 m above the ground and the bottom ArUco markers
# (0.10 m, 3 cm outside the opening's corners) still fit on the entrance face above the ground
# (their lower edge is at z = 0.07 m).
name: straight
cross_section: square
size: 0.60
wall_thickness: 0.05
centerline:
  - [0.0, 0.0, 0.50]
  - [6.0, 0.0, 0.50]
markers:
  dictionary: DICT_4X4_50
  ids: [0, 1, 2, 3]          # top-left, top-right, bottom-right, bottom-left seen from the start
  side: 0.10
start:                       # 2.5 m before the entrance on the axis line, facing it
  position: [-2.5, 0.0, 0.50]
  yaw_deg: 0
texture_seed: 1
