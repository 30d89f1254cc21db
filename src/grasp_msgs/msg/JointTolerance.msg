# Same fields and semantics as control_msgs/msg/JointTolerance (Jazzy, control_msgs 5.x).
# A tolerance of 0: the server's default; -1: no limit.
string name
float64 position              # rad or m
float64 velocity              # rad/s or m/s
float64 acceleration          # rad/s^2 or m/s^2
