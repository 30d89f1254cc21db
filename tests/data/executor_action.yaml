# The executor sends its motions as FollowJointTrajectory goals, with no contact guard of
# its own: a descent onto a part is stopped by the arm's reflex, which the controller's
# result reports.
grasp_executor:
  ros__parameters:
    arm_command: action
    contact_force: 0.0
