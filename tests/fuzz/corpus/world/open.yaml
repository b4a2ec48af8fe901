# Open area (no tunnel, only the ground plane): a 6 m straight reference line at 1.0 m height for
# open-air comparison flights. No entrance face, so no markers.
name: open
cross_section: none
centerline:
  - [0.0, 0.0, 1.0]
  - [6.0, 0.0, 1.0]
start:                       # 2.5 m before the reference line, facing along it
  position: [-2.5, 0.0, 1.0]
  yaw_deg: 0
texture_seed: 1
