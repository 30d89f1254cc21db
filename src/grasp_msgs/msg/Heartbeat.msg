# A node's sign of life on /cell/heartbeat, sent by a steady-clock timer of its main executor
# (grasp_common.node_main): cell_monitor reports a node whose beats stop, or one of whose
# threads has not run for too long, as unresponsive.
std_msgs/Header header        # stamp: system (wall) time of the beat, also under sim time; no frame
string node                   # fully qualified node name
string[] threads              # the node's threads that beat: executor, side, loop
float64[] silent              # per thread, seconds of steady time since it last ran
