# Attack (issue 10): the second mass was silently ignored (yaml-cpp keeps the first).
physics:
  mass: 2.0
  mass: 9.0
