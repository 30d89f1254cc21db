# Parameters of grasp_vision side_camera_vision. SI units.
/**:
  ros__parameters:
    camera:
      eye: [0.5, -0.55, 0.20]       # m: the side camera's calibrated position (sim.yaml side_camera.eye)
      target: [0.5, 0.0, 0.15]      # m: a point on its optical axis
    radius: 0.20                    # m around the tool's vertical axis
    table_height: 0.0
    min_height_above_table: 0.03    # m: the table and what lies on it are lower
    finger_reach: 0.012             # m below the tool frame
    table_frame: table
