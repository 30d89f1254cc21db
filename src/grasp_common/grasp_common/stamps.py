"""Stamps as numbers. No rclpy."""


def seconds(stamp):
    """builtin_interfaces Time or Duration (``sec``, ``nanosec``) in seconds."""
    return stamp.sec + stamp.nanosec * 1e-9
