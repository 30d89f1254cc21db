# The simulator's gripper speaking as a Robotiq 2F-85 on ros2_robotiq_gripper's
# GripperActionController does (docs/real_cell.md, a UR with a Robotiq): a GripperCommand
# position is the knuckle joint's angle, 0 rad wide open (85 mm), 0.7929 rad closed. The
# simulated fingers are still the Panda's, whose joint states add up to the opening.
/**:
  ros__parameters:
    gripper.command_position: knuckle_angle
    gripper.stroke: 0.085
    gripper.closed_angle: 0.7929
