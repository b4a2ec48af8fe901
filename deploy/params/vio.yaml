# Fly the mission on the visual-inertial odometry instead of the truth stand-in:
#   tunnelfly-vehicle --params deploy/params/vio.yaml ...   (tunnelfly-sweep takes it too)
# The VIO tracks features on the grey camera at run.feature_rate_hz (half the 30 Hz capture
# rate). The grey camera runs at 320x240 here: the tracker and the entrance markers work at that
# size, and a blurred 640x480 frame costs ~50 ms to render, which alone would hold the mission
# below real time on this 2-core machine (docs/estimation.md has the figures).
estimator:
  truth_stand_in: 0
run:
  feature_rate_hz: 15
camera:
  grey:
    width: 320
    height: 240
