"""Angles: those with a direction only up to a half turn, and roll-pitch-yaw rotations.
No rclpy."""

import math

import numpy as np


def wrap_half_turn(angle):
    """Wrap to (-pi/2, pi/2]: an axis (a silhouette's least-inertia axis, a parallel
    gripper's closing line) at angle and at angle + pi is the same."""
    angle = math.fmod(angle, math.pi)
    if angle <= -math.pi / 2:
        angle += math.pi
    elif angle > math.pi / 2:
        angle -= math.pi
    return angle


def rpy_matrix(rpy):
    """The rotation matrix of roll, pitch, yaw (rad): about the fixed x, then y, then z
    axes, as URDF's ``rpy`` (Rz Ry Rx, in closed form)."""
    roll, pitch, yaw = rpy
    cr, sr, cp, sp, cy, sy = (
        math.cos(roll),
        math.sin(roll),
        math.cos(pitch),
        math.sin(pitch),
        math.cos(yaw),
        math.sin(yaw),
    )
    return np.array(
        [
            [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr],
        ]
    )
