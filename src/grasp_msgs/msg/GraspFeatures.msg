# Features of a grasp line on a silhouette, for both papers' learners.
# Zhang & Roessler: the orientation learner's state (L, theta1..theta4) and D.
float64 length                # L, m: grasp-line length between the two contact points
float64 theta1                # rad in [0, pi), angles from the grasp line (counter-clockwise) to the contour
float64 theta2                #   segments flanking contact 1 (theta1, theta2)
float64 theta3                #   and contact 2 (theta3, theta4)
float64 theta4
float64 distance              # D, m: grasp-line centre to the centre of area
# Kamon, Flash & Edelman: quality parameters (a1, a2, d).
float64 a1                    # rad, grasp line vs boundary normal at P1
float64 a2                    # rad, grasp line vs boundary normal at P2
float64 d                     # 1, distance centre of mass to grasp line / main-axis length
bool fingers_cover            # the gripper opens wide enough and the line crosses the object
bool fingers_clear            # neither open fingertip's footprint overlaps the silhouette:
                              #   the descent does not come down on the part
geometry_msgs/Point contact1  # m, table frame
geometry_msgs/Point contact2
