# The simulator and the executor speaking as a Franka's drivers do (cell_real_params.yaml's
# example): a GripperCommand position is half the opening (franka_gripper), motions go as
# FollowJointTrajectory goals (fr3_arm_controller), and the executor has no contact guard
# of its own: a descent onto a part is stopped by the arm's reflex, which the controller's
# result reports.
/**:
  ros__parameters:
    gripper.command_position: half_opening
grasp_executor:
  ros__parameters:
    arm_command: action
    contact_force: 0.0
