/**:
  ros__parameters:
    expected_nodes: [sim, cell_monitor, grasp_executor, hand_camera_vision]
    period: 1.0            # s of wall time between reports
