# Parameters of grasp_sim grasp_executor. SI units, radians.
/**:
  ros__parameters:
    robot_description_file: ""        # empty: pybullet_data's Franka Panda
    base_link: panda_link0            # the arm's base = the table frame
    tip_link: panda_grasptarget       # tool frame between the finger pads
    table_frame: table
    max_joint_speed: 1.0              # rad/s peak
    min_motion_time: 0.5              # s
    goal_tolerance: 0.01              # rad
    settle_time: 0.3                  # s (as the in-process trial): the free hand's tare follows it
    motion_timeout_margin: 2.0        # s
    gripper_timeout: 5.0              # s
    wall_timeout: 120.0               # s of wall time (a stalled /clock)
    min_wall_wait: 2.0                # s of wall time before a sim-time timeout counts
    trajectory_points: 10
    contact_force: 10.0               # N: the descent stops (and backs off) when the wrist force
                                      # moves this far from the free hand's; 0: no guard
    contact_window: 0.1               # s before the descent whose mean force is the free hand's
    gripper:
      open_position: 0.08             # m
      open_effort: 20.0               # N
    hand_camera:                      # optical frame in the tool frame (as in sim.yaml)
      xyz: [0.07, 0.0, -0.105]
      rpy: [0.0, 0.0, 0.0]
