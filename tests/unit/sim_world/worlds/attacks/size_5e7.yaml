# Attack (issue 10): a giant section reached the geometry and crashed check_self_intersection.
name: straight
cross_section: square
size: 5e7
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
