# A simulator that pauses 0.1 s into rest, counts 0.4 s past a trajectory's planned end as
# motion while the arm has not arrived, and streams its hand camera at 1 Hz of sim time
# (tests/test_sim_pause_streaming.py): the pause must wait for a frame of the world at rest.
/**:
  ros__parameters:
    pause_when_idle: 0.1
    motion_watch: 0.4
    hand_camera:
      rate: 1.0
    side_camera:
      rate: 0.0
