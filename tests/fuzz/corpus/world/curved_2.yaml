# Curved tunnel, case 2: 2 m straight, 45 deg left bend of radius 2.5 m, 2.5 m straight.
# Square tunnels: 0.6 m inner side, 0.05 m walls. The axis runs at z = 0.50 m so the floor is 0.20 m
# above the ground and the bottom ArUco markers (0.10 m, 3 cm outside the opening's corners) still fit
# on the entrance face above the ground (their lower edge is at z = 0.07 m).
name: curved_2
cross_section: square
size: 0.60
wall_thickness: 0.05
centerline:
  - [0.000, 0.000, 0.500]
  - [0.500, 0.000, 0.500]
  - [1.000, 0.000, 0.500]
  - [1.500, 0.000, 0.500]
  - [2.000, 0.000, 0.500]
  - [2.488, 0.048, 0.500]
  - [2.957, 0.190, 0.500]
  - [3.389, 0.421, 0.500]
  - [3.768, 0.732, 0.500]
  - [4.121, 1.086, 0.500]
  - [4.475, 1.439, 0.500]
  - [4.828, 1.793, 0.500]
  - [5.182, 2.146, 0.500]
  - [5.536, 2.500, 0.500]
markers:
  dictionary: DICT_4X4_50
  ids: [0, 1, 2, 3]          # top-left, top-right, bottom-right, bottom-left seen from the start
  side: 0.10
start:                       # 2.5 m before the entrance on the axis line, facing it
  position: [-2.5, 0.0, 0.50]
  yaw_deg: 0
texture_seed: 12
