/**:
  ros__parameters:
    tare_window: 0.15         # s before the descent
    hold_skip: 0.3            # s
    lift_threshold: 0.03      # N
    slip_fraction: 0.5
    d_scale: 100.0            # 1/m
    p_const: 3.0
    torque_scale: 0.01        # N m
    position_const: 3.0
    isotropic_ratio: 0.85     # minor / major extent above which Theta_diff is not counted (no axis)
    buffer_seconds: 120.0
