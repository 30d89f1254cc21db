# A simulator that stops stepping after 0.3 s of sim time at rest with no command
# (tests/test_sim_pause.py).
/**:
  ros__parameters:
    pause_when_idle: 0.3
