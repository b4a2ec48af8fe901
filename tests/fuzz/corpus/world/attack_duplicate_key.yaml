# Attack (issue 10): a second size was silently ignored (yaml-cpp keeps the first).
name: straight
cross_section: square
size: 0.60
wall_thickness: 0.05
size: 0.90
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
