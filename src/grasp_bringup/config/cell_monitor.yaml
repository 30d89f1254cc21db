/**:
  ros__parameters:
    expected_nodes: [sim, cell_monitor, grasp_executor, hand_camera_vision, side_camera_vision, self_valuation, orientation_learner, position_learner, object_similarity, grasp_supervisor, kamon_learner]
    period: 1.0            # s of wall time between reports
