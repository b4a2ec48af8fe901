# A user-made world: a wider 0.9 m square duct with a gentle 25 deg right turn, and markers from
# another ArUco dictionary (5x5) than the catalogue uses.
name: wide_duct
cross_section: square
size: 0.90
wall_thickness: 0.06
centerline:
  - [0.0, 0.0, 0.65]
  - [2.0, 0.0, 0.65]
  - [4.0, -0.45, 0.65]
  - [6.0, -1.35, 0.65]
markers:
  dictionary: DICT_5X5_100
  ids: [10, 11, 12, 13]
  side: 0.12
start:
  position: [-2.5, 0.0, 0.65]
texture_seed: 9
