# What the hand camera sees of the object on the table: from pixels only.
uint8 STATUS_OK = 0
uint8 STATUS_NO_OBJECT = 1          # nothing but table in the image
uint8 STATUS_CUT_BY_BORDER = 2      # the silhouette touches the image border
uint8 STATUS_BAD_IMAGE = 3          # empty, black, wrong encoding or size

std_msgs/Header header              # stamp of the image; frame_id of the metric fields (table)
uint8 status
string status_message
string camera_frame_id
geometry_msgs/Pose camera_pose      # camera pose in header.frame_id at the image's stamp

# In pixels (u right, v down)
float64 centroid_u_px
float64 centroid_v_px
float64 axis_angle_px               # rad, least-inertia axis in the image, in (-pi/2, pi/2]
float64 area_px
int32[4] bbox_px                    # u_min, v_min, width, height
geometry_msgs/Point[] contour_px    # polygon vertices from contour tracking (x=u, y=v)

# In metres, in the table frame
geometry_msgs/Point centroid        # centre of area
float64 axis_angle                  # rad in (-pi, pi]: the least-inertia axis, directed from the bounding-box
                                    # centre to the centre of area (or, symmetric, towards the tall parts)
float64 area                        # m^2
float64 major_length                # m, extent along the least-inertia axis
float64 minor_length                # m, extent across it
geometry_msgs/Point[] contour       # polygon vertices (z = table height)

# Occlusion: a part standing above the silhouette plane hides what lies behind it in
# perspective. occluded_area is the area next to the silhouette so hidden; when
# has_view_point, a second image with the camera centred over view_point sees around it.
float64 occluded_area               # m^2
bool has_view_point
geometry_msgs/Point view_point      # table frame, over the object's tallest parts
MedialAxisTree tree
