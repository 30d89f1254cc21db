# Tests that read the sensor streams pace the simulator so that a busy test process
# (2 cores, pytest in Python) keeps up with every sample.
/**:
  ros__parameters:
    real_time_factor: 3.0
