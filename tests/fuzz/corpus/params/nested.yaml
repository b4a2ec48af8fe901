physics:
  mass: 1.5
control:
  se3:
    kp_xy: 6.0
planning.samples: 16
