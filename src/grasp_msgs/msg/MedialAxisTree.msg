# The silhouette's medial axis as a rooted ordered tree (Zhang & Roessler, section 6).
# Nodes are listed in preorder; node 0 is the root and parent[0] == -1. Children of a
# node appear in their order (by angle, counter-clockwise from the branch to the parent).
int32[] parent               # index of each node's parent, -1 for the root
float64[] branch_length      # m, length of the branch that leads to the node (0 at the root)
geometry_msgs/Point[] position   # m, node positions in the table frame (z = 0)
