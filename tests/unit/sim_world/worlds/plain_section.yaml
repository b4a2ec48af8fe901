# The straight tunnel of the paper with a 2 m painted section (s = 2.0-4.0 m): its walls are one
# uniform mid-grey, so the camera sees nothing there for the feature tracker to hold on to except
# the textured walls before and after it: the VIO's textureless-wall failure path (docs/estimation.md).
name: plain_section
cross_section: square
size: 0.60
wall_thickness: 0.05
centerline:
  - [0.0, 0.0, 0.50]
  - [6.0, 0.0, 0.50]
markers:
  dictionary: DICT_4X4_50
  ids: [0, 1, 2, 3]
  side: 0.10
start:
  position: [-2.5, 0.0, 0.50]
  yaw_deg: 0
texture_seed: 1
plain_walls:
  - [2.0, 4.0]
