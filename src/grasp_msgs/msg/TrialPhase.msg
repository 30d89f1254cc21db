# A phase event of a grasp trial, published by the grasp executor when a phase starts.
uint8 IDLE = 0
uint8 MOVE_ABOVE = 1
uint8 DESCEND = 2
uint8 CLOSE = 3
uint8 LIFT = 4
uint8 HOLD = 5
uint8 LOWER = 6
uint8 OPEN = 7
uint8 RETREAT = 8
uint8 DONE = 9
uint8 ABORTED = 10

std_msgs/Header header        # stamp: sim (or robot) time the phase started
string trial_id
uint8 phase
