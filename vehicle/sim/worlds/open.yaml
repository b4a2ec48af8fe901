# Open area (no tunnel, only the ground plane): a 6 m straight reference line at 1.0 m height for
# open-air comparison flights. No entrance face, so no markers. The air is not still: light air
# (Beaufort 1, a mean wind of 0.3-1.5 m/s) with gusts of 0.2 m/s std (15-30 % turbulence intensity,
# usual near the ground), so the open-air flights have the control error of a real broad area.
name: open
cross_section: none
centerline:
  - [0.0, 0.0, 1.0]
  - [6.0, 0.0, 1.0]
start:                       # 2.5 m before the reference line, facing along it
  position: [-2.5, 0.0, 1.0]
  yaw_deg: 0
texture_seed: 1
wind:
  gust_std: 0.2               # [m/s] horizontal gust std (vertical: half of it)
  length: 3.0                 # [m] gust correlation length (~3 x the flight height)
  advection: 1.0              # [m/s] mean wind carrying the gusts
