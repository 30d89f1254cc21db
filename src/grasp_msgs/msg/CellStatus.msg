# What the cell monitor sees of the graph.
std_msgs/Header header
string[] nodes                # fully qualified names of the nodes alive
string[] missing              # expected nodes not seen
string[] unresponsive         # 'NODE: what stopped answering' (its heartbeat, a thread of it)
bool clock_running            # /clock advanced during the last period
bool sim_paused               # the simulator paused itself while idle (sim/paused)
string[] catalog              # objects the simulator can spawn
