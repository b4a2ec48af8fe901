# A user-made world (not in the catalogue): a 0.7 m circular pipe with an S-bend, 30 deg each way.
name: s_bend_pipe
cross_section: circle
size: 0.70
wall_thickness: 0.04
centerline:
  - [0.0, 0.0, 0.60]
  - [1.0, 0.0, 0.60]
  - [2.0, 0.25, 0.60]
  - [3.0, 0.75, 0.60]
  - [4.0, 1.0, 0.60]
  - [5.0, 1.0, 0.60]
markers:
  dictionary: DICT_4X4_50
  ids: [4, 5, 6, 7]
  side: 0.10
start:
  position: [-2.5, 0.0, 0.60]
  yaw_deg: 0
texture_seed: 21
