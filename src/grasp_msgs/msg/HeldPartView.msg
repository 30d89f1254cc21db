# The hand camera's view of what hangs from the hand (input of the hold-view check):
# published by hand_camera_vision for every hand-camera image with a depth image.
std_msgs/Header header        # stamp of the image; frame_id: the table frame of min_height
bool part_visible             # enough pixels above the table by min_height_above_table
float64 min_height            # m, lowest such point above the table (0 when not visible)
