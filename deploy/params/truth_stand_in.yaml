# Fly the mission on the truth stand-in (TruthPoseEstimator: the simulator's true state plus a
# documented Gauss-Markov error) instead of the visual-inertial odometry, which is the default:
#   tunnelfly-vehicle --params deploy/params/truth_stand_in.yaml ...   (tunnelfly-sweep takes it too)
# For debugging the planner, the controller or the mission apart from the estimator. The feature
# tracker still runs (15 Hz), so the paper's tracked-features metric is still measured.
estimator:
  truth_stand_in: 1
