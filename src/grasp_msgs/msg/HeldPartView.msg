# The hand camera's view of what hangs from the hand (input of the hold-view and grip-view
# checks): published by hand_camera_vision for every hand-camera image with a depth image.
std_msgs/Header header        # stamp of the image; frame_id: the table frame of min_height
bool part_visible             # enough pixels above the table by min_height_above_table
float64 min_height            # m, lowest such point above the table (0 when not visible)
# grip view (grasp_vision/grip_view.py): the depth (m along the camera's optical axis) of
# every grid_step-th pixel higher than grip_view.min_height above the table, NaN elsewhere,
# row by row; empty when the image could not be used
uint32 grid_step              # px
uint32 grid_width             # columns of part_depth
uint32 grid_height            # rows of part_depth
float32[] part_depth          # m
