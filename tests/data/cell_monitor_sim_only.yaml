/**:
  ros__parameters:
    expected_nodes: [sim, cell_monitor]
    period: 0.5
