# Parameters of grasp_bringup cell_monitor in the default cell (cell.yaml).
# Only what the default cell sets differently from the node's defaults, each with the reason.
# Every parameter, its default, range and meaning: docs/parameters.md (./cell params).
/**:
  ros__parameters:
    # the nodes of the default cell (cell.yaml), which cell/status reports as missing
    expected_nodes: [sim, cell_monitor, grasp_executor, hand_camera_vision, side_camera_vision,
                     self_valuation, orientation_learner, position_learner, object_similarity,
                     grasp_supervisor, kamon_learner]
