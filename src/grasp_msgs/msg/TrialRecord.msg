# Everything about one grasp trial, as written to the cell's store.
std_msgs/Header header
string trial_id
string object_name            # label for reports; learners do not see it
string strategy               # zhang, kamon, heuristic, centroid
string learner                # orientation, position, kamon, none
uint32 episode
uint32 step
GraspPose2D grasp
GraspFeatures features
float64 rotation              # rad, orientation learner's action
float64 translation_x         # m, position learner's action
float64 translation_y         # m
GraspValuation valuation
uint8 executor_result         # ExecuteGrasp result code
