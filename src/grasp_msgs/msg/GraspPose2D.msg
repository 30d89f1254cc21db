# A grasp on the table plane: the centre of the grasp line and the gripper yaw.
# The fingers close along the grasp line, whose direction is yaw (REP 103: radians,
# counter-clockwise about the table's z axis, x forward).
std_msgs/Header header   # frame_id: the table frame
float64 x                # m
float64 y                # m
float64 yaw              # rad, direction of the grasp line (closing direction)
