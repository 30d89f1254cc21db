# The parameters of a real cell (cell_real.yaml) that differ from the nodes' defaults, one
# section per node; each with its reason. Every parameter: docs/parameters.md.
cell_monitor:
  ros__parameters:
    # the nodes of cell_real.yaml (no simulator; no side camera: the zhang strategy values
    # its trials from the wrist and the hand camera alone)
    expected_nodes: [cell_monitor, grasp_executor, hand_camera_vision, self_valuation,
                     orientation_learner, position_learner, object_similarity,
                     grasp_supervisor, kamon_learner]
grasp_executor:
  ros__parameters:
    # your arm's URDF (e.g. xacro fr3.urdf.xacro > fr3.urdf); the kinematics need its joints
    robot_description_file: /etc/grasp_cell/fr3.urdf
    base_link: fr3_link0                # the table frame: grasp goals are given in it
    tip_link: fr3_hand_tcp              # between the finger pads
    finger_joints: [fr3_finger_joint1, fr3_finger_joint2]
    # the drivers' actions, by name: ROS 2 Jazzy applies no remapping to an action
    # (ros2/ros2#1312), so a remapping in cell_real.yaml would not reach them
    gripper_action: /fr3_gripper/gripper_action
    trajectory_action: /fr3_arm_controller/follow_joint_trajectory
    # motions as goals of fr3_arm_controller's follow_joint_trajectory action: the
    # controller's result ends each one (and says when the arm's reflex stopped it)
    arm_command: action
    # franka_gripper's gripper_action reads command.position as each finger's travel, half
    # the opening (a GripperActionController on a gap joint: opening, the default)
    gripper.command_position: half_opening
    # where the camera's optical frame sits in the tool frame (measure or calibrate it)
    hand_camera.xyz: [0.05, 0.0, -0.09]
    hand_camera.rpy: [0.0, 0.0, 0.0]
    # the safety envelope: a quarter of the simulated speeds until the cell is known, and a
    # box over your table (measure it in the base frame) that every grasp and view lies in
    speed_scale: 0.25
    workspace.x: [0.30, 0.70]
    workspace.y: [-0.25, 0.25]
    workspace.z_max: 0.60
    workspace.keep_out: 0.003           # fingertips never lower than 3 mm above the table
grasp_supervisor:
  ros__parameters:
    camera_trigger: false               # the driver streams; it has no trigger service
