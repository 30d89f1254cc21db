# The side camera's view of a held object (input of Kamon's grade).
std_msgs/Header header
bool object_visible
float64 min_height            # m, lowest point of the object relative to the fingertips
