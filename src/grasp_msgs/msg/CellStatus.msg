# What the cell monitor sees of the graph.
std_msgs/Header header
string[] nodes                # fully qualified names of the nodes alive
string[] missing              # expected nodes not seen
string[] unresponsive         # 'NODE: what stopped answering' (its heartbeat, a thread of it)
bool clock_running            # /clock advanced during the last period
string[] catalog              # objects the simulator can spawn
