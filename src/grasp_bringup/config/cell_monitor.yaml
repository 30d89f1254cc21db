/**:
  ros__parameters:
    expected_nodes: [sim, cell_monitor]
    period: 1.0            # s of wall time between reports
