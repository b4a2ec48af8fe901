# Curved tunnel, case 1: climbs 0.5 m and comes back down over 8 m (min radius ~2.5 m).
# Square tunnels: 0.6 m inner side, 0.05 m walls. The axis runs at z = 0.50 m so the floor is 0.20 m
# above the ground and the bottom ArUco markers (0.10 m, 3 cm outside the opening's corners) still fit
# on the entrance face above the ground (their lower edge is at z = 0.07 m).
name: curved_1
cross_section: square
size: 0.60
wall_thickness: 0.05
centerline:
  - [0.000, 0.000, 0.500]
  - [0.500, 0.000, 0.500]
  - [1.000, 0.000, 0.500]
  - [1.500, 0.000, 0.500]
  - [2.000, 0.000, 0.548]
  - [2.500, 0.000, 0.673]
  - [3.000, 0.000, 0.827]
  - [3.500, 0.000, 0.952]
  - [4.000, 0.000, 1.000]
  - [4.500, 0.000, 0.952]
  - [5.000, 0.000, 0.827]
  - [5.500, 0.000, 0.673]
  - [6.000, 0.000, 0.548]
  - [6.500, 0.000, 0.500]
  - [7.000, 0.000, 0.500]
  - [7.500, 0.000, 0.500]
  - [8.000, 0.000, 0.500]
markers:
  dictionary: DICT_4X4_50
  ids: [0, 1, 2, 3]          # top-left, top-right, bottom-right, bottom-left seen from the start
  side: 0.10
start:                       # 2.5 m before the entrance on the axis line, facing it
  position: [-2.5, 0.0, 0.50]
  yaw_deg: 0
texture_seed: 11
