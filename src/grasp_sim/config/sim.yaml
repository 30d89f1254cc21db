# Parameters of grasp_sim sim_node. SI units, radians.
/**:
  ros__parameters:
    seed: 0
    time_step: 0.0020833333333333333   # s (480 Hz)
    real_time_factor: 0.0              # sim s per wall s; 0: as fast as possible (every
                                       # reaction of the cell is in sim time)
    table_frame: table
    clock_rate: 100.0                  # Hz of sim time (every sim-time node takes each /clock)
    ft_rate: 100.0                     # Hz of sim time (a 100 Hz controller manager's broadcaster)
    joint_state_rate: 100.0
    reflex_force: 30.0                 # N: a moving arm stops when the contact forces on hand
                                       # and fingers sum to more (the arm's collision reflex); 0: off
    gripper:
      max_force: 70.0                  # N per finger
      speed: 0.1                       # m/s of gap
    ft:
      noise_force: 0.005               # N (std)
      noise_torque: 0.0002             # N m (std)
      bias_force: [0.0, 0.0, 0.0]
      bias_torque: [0.0, 0.0, 0.0]
    hand_camera:
      width: 640
      height: 480
      vertical_fov: 0.785398           # rad
      noise_std: 2.0
      rate: 0.0                        # Hz of sim time; 0: only on hand_camera/trigger
      xyz: [0.07, 0.0, -0.105]         # optical frame in the tool frame (m)
      rpy: [0.0, 0.0, 0.0]
    side_camera:
      rate: 0.0                        # 0: only on side_camera/trigger
