# Parameters of grasp_sim sim_node. SI units, radians.
# Only what the default cell sets differently from the node's defaults, each with the reason.
# Every parameter, its default, range and meaning: docs/parameters.md (./cell params).
/**:
  ros__parameters:
    hand_camera:
      rate: 0.0     # render only on hand_camera/trigger: the supervisor triggers every view
    side_camera:
      rate: 0.0     # only on side_camera/trigger: the supervisor triggers the graded views
    pause_when_idle: 0.1  # s: no stepping through a world at rest while the other nodes
                          # compute (docs/results/profile/); the executor commands its
                          # holds, and its watch past a motion's end counts as motion:
    motion_watch: 0.4     # s: the executor watches the joint states 0.3 s past a motion's
                          # planned end (from the arm's first move) for an arm stopped short
