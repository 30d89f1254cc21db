# tests/test_lost_command.py: a grasp executor that stands 1 s above the grasp (default
# 0.2 s), longer than the test simulator's pause_when_idle (0.3 s), so that a lost hold
# leaves it waiting on a paused clock; and one that gives up a wait after 30 s of wall
# time (default 120 s), so that the test fails soon if nothing sends it again.
/**:
  ros__parameters:
    still_before_descent: 1.0
    wall_timeout: 30.0
