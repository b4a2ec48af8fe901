# Curved tunnel, case 3: S-bend, 40 deg left then 40 deg right at radius 2.5 m (yaw swings by 40 deg).
# Square tunnels: 0.6 m inner side, 0.05 m walls. The axis runs at z = 0.50 m so the floor is 0.20 m
# above the ground and the bottom ArUco markers (0.10 m, 3 cm outside the opening's corners) still fit
# on the entrance face above the ground (their lower edge is at z = 0.07 m).
name: curved_3
cross_section: square
size: 0.60
wall_thickness: 0.05
centerline:
  - [0.000, 0.000, 0.500]
  - [0.500, 0.000, 0.500]
  - [1.000, 0.000, 0.500]
  - [1.500, 0.000, 0.500]
  - [2.077, 0.067, 0.500]
  - [2.622, 0.266, 0.500]
  - [3.107, 0.585, 0.500]
  - [3.490, 0.906, 0.500]
  - [3.975, 1.225, 0.500]
  - [4.520, 1.424, 0.500]
  - [5.097, 1.491, 0.500]
  - [5.597, 1.491, 0.500]
  - [6.097, 1.491, 0.500]
  - [6.597, 1.491, 0.500]
markers:
  dictionary: DICT_4X4_50
  ids: [0, 1, 2, 3]          # top-left, top-right, bottom-right, bottom-left seen from the start
  side: 0.10
start:                       # 2.5 m before the entrance on the axis line, facing it
  position: [-2.5, 0.0, 0.50]
  yaw_deg: 0
texture_seed: 13
