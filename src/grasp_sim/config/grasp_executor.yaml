# Parameters of grasp_sim grasp_executor. SI units, radians.
/**:
  ros__parameters:
    robot_description_file: ""        # empty: pybullet_data's Franka Panda
    base_link: panda_link0            # the arm's base = the table frame
    tip_link: panda_grasptarget       # tool frame between the finger pads
    table_frame: table
    # the motions' timing (grasp_sim.grasp_plan.Timing: the in-process trial's too)
    max_joint_speed: 2.0              # rad/s peak (a Panda's joints allow 2.2-2.6)
    max_joint_acceleration: 7.5       # rad/s^2 peak (a Panda's slowest joint: 7.5); 0: no limit
    min_motion_time: 0.5              # s: approach, lift and lower take at least this
    goal_tolerance: 0.01              # rad
    settle_speed: 0.05                # rad/s: after a motion the arm counts as settled below this
    settle_timeout: 0.5               # s: the longest wait for it
    still_before_descent: 0.2         # s the hand stands still above the grasp: the free hand's
                                      # force (contact guard, the valuation's 0.15 s tare)
    still_before_close: 0.3           # s at the grasp before the fingers close
    still_before_hold: 0.3            # s after the lift before the hold: the part comes to rest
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
