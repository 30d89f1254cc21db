# The simulator at the wall clock's pace: for tests that sample the ground truth at a
# phase event (tests/test_grasp_executor.py), so that a 1 s hold lasts 1 s of wall time.
/**:
  ros__parameters:
    real_time_factor: 1.0
