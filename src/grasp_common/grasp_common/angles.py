"""Angles that have a direction only up to a half turn. No rclpy."""

import math


def wrap_half_turn(angle):
    """Wrap to (-pi/2, pi/2]: an axis (a silhouette's least-inertia axis, a parallel
    gripper's closing line) at angle and at angle + pi is the same."""
    angle = math.fmod(angle, math.pi)
    if angle <= -math.pi / 2:
        angle += math.pi
    elif angle > math.pi / 2:
        angle -= math.pi
    return angle
