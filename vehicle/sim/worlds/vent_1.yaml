# Vent pipe 1: 2 m straight, 60 deg left bend of radius 2 m, 2 m straight.
# Round vent pipe: 0.7 m inner diameter, 0.05 m walls. The axis starts at z = 0.60 m so the bottom
# ArUco markers (0.10 m, 3 cm outside the opening's bounding square) fit above the ground (lower edge
# at z = 0.12 m).
name: vent_1
cross_section: circle
size: 0.70
wall_thickness: 0.05
centerline:
  - [0.000, 0.000, 0.600]
  - [0.500, 0.000, 0.600]
  - [1.000, 0.000, 0.600]
  - [1.500, 0.000, 0.600]
  - [2.000, 0.000, 0.600]
  - [2.518, 0.068, 0.600]
  - [3.000, 0.268, 0.600]
  - [3.414, 0.586, 0.600]
  - [3.732, 1.000, 0.600]
  - [3.982, 1.433, 0.600]
  - [4.232, 1.866, 0.600]
  - [4.482, 2.299, 0.600]
  - [4.732, 2.732, 0.600]
markers:
  dictionary: DICT_4X4_50
  ids: [0, 1, 2, 3]          # top-left, top-right, bottom-right, bottom-left seen from the start
  side: 0.10
start:                       # 2.5 m before the entrance on the axis line, facing it
  position: [-2.5, 0.0, 0.60]
  yaw_deg: 0
texture_seed: 21
