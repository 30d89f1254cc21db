"""What the ground truth calls a good grasp (issue 43), for evaluation and reports only:
the learning loop never sees the simulator's truth. No rclpy.

A part is held level when it tilts at most TRUE_TILT in the hold (its up axis against the
one it had on the table), set back where it lay when it moved at most TRUE_MOVE and turned
at most TRUE_TILT, and the grasp line is on the centre of mass within TRUE_LINE (Zhang &
Roessler's Fig. 8a: 2-7 mm). ``./cell eval`` (grasp_evaluation) and ``./cell learn``'s
report (grasp_bringup.learn_job) both judge by these.
"""

TRUE_TILT = 5.0  # deg
TRUE_MOVE = 5.0  # mm
TRUE_LINE = 8.0  # mm
