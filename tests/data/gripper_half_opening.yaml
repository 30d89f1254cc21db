# A gripper driver whose GripperCommand position is half the finger opening
# (franka_gripper's gripper_action): the simulator serves it so, the executor speaks it.
/**:
  ros__parameters:
    gripper.command_position: half_opening
