# Same fields as control_msgs/msg/GripperCommand.
float64 position              # m, gap between the fingers
float64 max_effort            # N, maximum closing force; 0 or negative: no limit
