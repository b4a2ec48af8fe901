# Vent pipe 2: 45 deg right bend (radius 2 m), 45 deg left bend (radius 2.5 m), climbing 0.3 m on the way.
# Round vent pipe: 0.7 m inner diameter, 0.05 m walls. The axis starts at z = 0.60 m so the bottom
# ArUco markers (0.10 m, 3 cm outside the opening's bounding square) fit above the ground (lower edge
# at z = 0.12 m).
name: vent_2
cross_section: circle
size: 0.70
wall_thickness: 0.05
centerline:
  - [0.000, 0.000, 0.600]
  - [0.500, 0.000, 0.600]
  - [1.000, 0.000, 0.600]
  - [1.500, 0.000, 0.600]
  - [2.018, -0.068, 0.608]
  - [2.500, -0.268, 0.631]
  - [2.914, -0.586, 0.667]
  - [3.268, -0.939, 0.710]
  - [3.621, -1.293, 0.757]
  - [4.000, -1.604, 0.802]
  - [4.432, -1.835, 0.842]
  - [4.901, -1.977, 0.874]
  - [5.389, -2.025, 0.894]
  - [5.889, -2.025, 0.900]
  - [6.389, -2.025, 0.900]
  - [6.889, -2.025, 0.900]
markers:
  dictionary: DICT_4X4_50
  ids: [0, 1, 2, 3]          # top-left, top-right, bottom-right, bottom-left seen from the start
  side: 0.10
start:                       # 2.5 m before the entrance on the axis line, facing it
  position: [-2.5, 0.0, 0.60]
  yaw_deg: 0
texture_seed: 22
