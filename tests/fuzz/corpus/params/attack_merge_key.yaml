# Merge keys pull values in from elsewhere; every parameter must be written out.
base: &base {mass: 2.0}
physics:
  <<: *base
