# A user-made world: a square 0.6 m duct that ramps up 0.4 m and stays up.
name: ramp
cross_section: square
size: 0.60
centerline:
  - [0.0, 0.0, 0.50]
  - [1.5, 0.0, 0.50]
  - [3.0, 0.0, 0.70]
  - [4.5, 0.0, 0.90]
  - [6.0, 0.0, 0.90]
markers:
  dictionary: DICT_4X4_50
  ids: [0, 1, 2, 3]
  side: 0.10
start:
  position: [-2.5, 0.0, 0.50]
texture_seed: 5
