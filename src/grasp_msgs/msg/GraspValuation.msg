# The cell's own valuation of one trial, from the wrist F/T sensor and the hand camera.
std_msgs/Header header
string trial_id
bool lifted                   # force along the approach axis stepped up at lift-off
bool stable                   # lifted and held without slip
bool slipped                  # force fell towards zero while holding
float64 lift_force_step       # N, step of the force along the approach axis at lift-off
float64 hold_torque           # T, N m, torque about the gripper normal while holding
float64 theta_diff            # rad, change of the least-inertia axis angle by the grip
float64 d_diff                # m, displacement of the centre of area by the grip
float64 orientation_penalty   # -(theta_diff + d_diff) or -P_const
float64 position_penalty      # -|T| or the constant penalty
float64 force_noise           # N, std of the force at rest before the descent (largest axis)
float64 torque_noise          # N m, the same of the torque
bool sensor_ok                # false: the wrench is too noisy for the thresholds (not valued)
float64 grade                 # 0..100, Kamon's grade from the side camera (-1 if unused)
